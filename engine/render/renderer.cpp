#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

#include <glm/gtc/packing.hpp>

#include "render/frame_constants.h"
#include "render/options.h"

namespace ff {

bool Renderer::use_ray_query(const vk::Context& ctx, const RenderSettings& settings) {
    // validate() has refused rayquery on a device without it. auto takes ray queries on a GPU that has them;
    // on a CPU device (lavapipe) the compute-shader BVH traversal measured 1.6-2x faster (README "Surfaces").
    if (settings.surfaces == SurfacePath::automatic)
        return ctx.has_ray_query && ctx.properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU;
    return settings.surfaces == SurfacePath::rayquery && ctx.has_ray_query;
}

static_assert(FF_MAX_LIGHTS == max_lights, "the scene parser's light limit is the frame constants' light array");

Result<void> check_image_size(const vk::Context& ctx, uint32_t w, uint32_t h, const std::string& width_name,
                              const std::string& height_name) {
    const uint32_t limit = ctx.properties.limits.maxImageDimension2D;
    for (auto [v, name] : {std::pair{w, &width_name}, std::pair{h, &height_name}}) {
        if (v == 0) return fail(*name + ": 0, expected a positive size");
        if (v > limit)
            return fail(*name + ": " + std::to_string(v) + " exceeds the device limit of " + std::to_string(limit));
    }
    // The largest per-pixel buffer holds a vec4 per pixel.
    const uint64_t bytes = uint64_t(w) * h * 16, range = ctx.properties.limits.maxStorageBufferRange;
    // "scene.json: camera.width and camera.height", "--width and --height".
    std::string both = width_name + " and " + height_name;
    if (size_t colon = width_name.rfind(": "); colon != std::string::npos && height_name.starts_with(width_name.substr(0, colon + 2)))
        both = width_name + " and " + height_name.substr(colon + 2);
    if (bytes > range)
        return fail(both + ": " + std::to_string(w) + "x" + std::to_string(h) + " needs " +
                    std::to_string(bytes >> 20) + " MiB colour buffers, more than the device's storage-buffer limit of " +
                    std::to_string(range >> 20) + " MiB (at most " + std::to_string(range / 16) + " pixels)");
    return {};
}

Result<std::unique_ptr<Renderer>> Renderer::create(vk::Context& ctx, const Scene& scene, const SceneGeometry& geometry,
                                                   const RenderSettings& requested) {
    const RenderSettings settings = fit_to_device(requested, ctx, uint32_t(scene.lights.size()));
    if (auto ok = validate(settings, ctx, uint32_t(scene.lights.size())); !ok) return std::unexpected(ok.error());
    FF_TRY(gpu, upload_scene(ctx, geometry, use_ray_query(ctx, settings), settings.spatial_order));
    return create(ctx, scene, std::make_shared<const GpuScene>(std::move(gpu)), settings);
}

Result<std::unique_ptr<Renderer>> Renderer::create(vk::Context& ctx, const Scene& scene,
                                                   std::shared_ptr<const GpuScene> gpu, const RenderSettings& requested) {
    const RenderSettings settings = fit_to_device(requested, ctx, uint32_t(scene.lights.size()));
    std::unique_ptr<Renderer> r(new Renderer());
    r->ctx_ = &ctx;
    r->scene_ = scene;
    r->settings_ = settings;
    const uint32_t w = scene.camera.width, h = scene.camera.height;
    if (auto ok = check_image_size(ctx, w, h, "camera.width", "camera.height"); !ok)
        return std::unexpected(ok.error());
    if (scene.lights.size() > FF_MAX_LIGHTS)
        return fail("lights: " + std::to_string(scene.lights.size()) + " lights, at most " +
                    std::to_string(FF_MAX_LIGHTS) + " are supported");
    if (auto ok = validate(settings, ctx, uint32_t(scene.lights.size())); !ok) return std::unexpected(ok.error());
    const bool rq = use_ray_query(ctx, settings);
    if (rq && !gpu->has_tlas) return fail("surfaces: the scene was uploaded without ray-query structures");
    r->gpu_ = std::move(gpu);
    const bool dom = settings.hair_shadow_mode == HairShadowMode::dom;
    FF_TRY(shadow, ShadowPass::create(ctx, settings.shadow_res, hair_map_res(settings),
                                      uint32_t(std::max<size_t>(scene.lights.size(), 1)), dom ? settings.dom_layers : 0));
    r->shadow_ = std::move(shadow);
    FF_TRY(surface, SurfacePass::create(ctx, rq, w, h));
    r->surface_ = std::move(surface);
    const bool lists = settings.visibility == Visibility::lists;
    FF_TRY(strands, StrandPass::create(ctx, w, h, settings.fragment_budget, h, lists));
    r->strands_ = std::move(strands);
    if (!lists) {
        const uint32_t slots = std::max(r->gpu_->full.capacity_segments, r->gpu_->segment_count);
        FF_TRY(tiles, TilePass::create(ctx, w, h, settings.fragment_budget, slots));
        r->tiles_ = std::move(tiles);
    }
    const uint32_t lights = uint32_t(scene.lights.size());
    if (auto ok = r->strands_.reserve_points(ctx, r->gpu_->point_count, r->gpu_->strand_count, lights); !ok)
        return std::unexpected(ok.error());
    if (settings.lod) {
        FF_TRY(lod, LodPass::create(ctx, *r->gpu_));
        r->lod_ = std::move(lod);
    }
    if (lists) {
        FF_TRY(resolve, ResolvePass::create(ctx, settings.method == Method::zbuffer ? 1u : settings.max_per_pixel));
        r->resolve_ = std::move(resolve);
    }
    FF_TRY(timer, vk::Timer::create(ctx, 8 + 2 * h));
    r->timer_ = std::move(timer);

    uint64_t px = uint64_t(w) * h;
    FF_TRY(frame, vk::Buffer::create(ctx, sizeof(gpu::GpuFrame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::Memory::host,
                                     "frame constants"));
    FF_TRY(sc, vk::Buffer::create(ctx, px * 16, 0, vk::Memory::gpu, "surface colour"));
    FF_TRY(sd, vk::Buffer::create(ctx, px * 4, 0, vk::Memory::gpu, "surface depth"));
    FF_TRY(oc, vk::Buffer::create(ctx, px * 16, 0, vk::Memory::gpu, "output colour"));
    FF_TRY(od, vk::Buffer::create(ctx, px * 4, 0, vk::Memory::gpu, "output depth"));
    r->frame_ = std::move(frame);
    r->surface_color_ = std::move(sc);
    r->surface_depth_ = std::move(sd);
    r->out_color_ = std::move(oc);
    r->out_depth_ = std::move(od);
    return r;
}

void Renderer::set_camera(const CameraDesc& camera) {
    FF_CHECK(camera.width == scene_.camera.width && camera.height == scene_.camera.height);
    scene_.camera = camera;
}

void Renderer::set_lights(const std::vector<LightDesc>& lights) {
    FF_CHECK(lights.size() == scene_.lights.size());
    bool moved = false;
    for (size_t i = 0; i < lights.size(); ++i) {
        const LightDesc &a = lights[i], &b = scene_.lights[i];
        FF_CHECK(a.type == b.type);
        moved |= a.position != b.position || a.direction != b.direction || a.cone_deg != b.cone_deg;
    }
    scene_.lights = lights;
    if (moved) mesh_shadows_valid_ = hair_shadows_valid_ = false;
}

std::vector<uint32_t> Renderer::drawn_strands() const {
    const DrawList& l = *camera_list();
    std::vector<glm::uvec2> ranges(l.capacity_strands);
    if (!ranges.empty()) vk::download(*ctx_, l.strands, ranges.data(), ranges.size() * sizeof(glm::uvec2));
    std::vector<uint32_t> kept;
    for (uint32_t k = 0; k < ranges.size(); ++k)
        if (ranges[k].y > 0) kept.push_back(k);
    return kept;
}

const DrawList* Renderer::camera_list() const { return lod_ ? &lod_->list() : &gpu_->full; }

float Renderer::light_thin_px() const {
    return lod_ && settings_.hair_shadow_mode == HairShadowMode::dom ? settings_.lod_px : 0.0f;
}

uint32_t Renderer::hair_method() const {
    switch (settings_.method) {
        case Method::unsorted: return FF_HAIR_UNSORTED;
        case Method::zbuffer: return FF_HAIR_ZBUFFER;
        case Method::wboit: return FF_HAIR_WBOIT;
        default: return FF_HAIR_BLEND;
    }
}

// ---- The frame as steps ----------------------------------------------------------------------------
// A frame is a list of named steps, built by frame_steps() (everything up to the strands' visibility) and
// visibility_steps() (which needs the counts of the steps before it), run by run_steps() under one timing policy,
// read back by read_back() and reported by collect_stats(). Passes record their work and barriers; none times
// itself.

bool Renderer::run_steps(const std::vector<Step>& steps, PassTimes& times) {
    auto proceed = [&](const Step& st) { return !proceed_ || !*proceed_ || (*proceed_)(st.name); };
    // On a GPU the steps go into one submission, each bracketed by timestamps (and a cancel takes effect before
    // the submission). On a CPU device (lavapipe) timestamps do not bracket a pass's work (it may still run when
    // the next timestamp is written), so each step is its own submission, timed on the host.
    if (steps.empty()) return true;
    if (ctx_->properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU) {
        if (!proceed(steps.front())) return false;
        ctx_->run([&](VkCommandBuffer cmd) {
            timer_.begin_frame(cmd);
            for (const Step& st : steps) {
                timer_.begin(cmd, st.name);
                st.record(cmd);
                timer_.end(cmd);
            }
        });
        for (auto& [name, ms] : timer_.results()) times.add(name, ms);
        return true;
    }
    for (const Step& st : steps) {
        if (!proceed(st)) return false;
        auto s0 = std::chrono::steady_clock::now();
        ctx_->run([&](VkCommandBuffer cmd) { st.record(cmd); });
        times.add(st.name, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count());
    }
    return true;
}

void Renderer::PassTimes::add(const std::string& name, double ms) {
    for (auto& [n, t] : passes)
        if (n == name) {
            t += ms;
            return;
        }
    passes.emplace_back(name, ms);
}

std::vector<Renderer::Step> Renderer::frame_steps() {
    std::vector<Step> steps;
    const uint32_t w = scene_.camera.width, h = scene_.camera.height;
    // Shadow buffers depend on the lights and the geometry, not on the camera: they are made on the first
    // frame and kept unless settings.cache_shadows is off (a Renderer's scene and settings do not change; the
    // viewer makes a new one when they do).
    if (!mesh_shadows_valid_ || !hair_shadows_valid_) strands_.shadows_changed();  // the lit fractions kept are stale
    if (!mesh_shadows_valid_)
        steps.push_back({"shadow.mesh", [this](VkCommandBuffer cmd) { shadow_.record_mesh(cmd, frame_, *gpu_); }});
    if (!hair_shadows_valid_) {
        // The light views draw every strand; with level of detail the deep opacity maps thin them
        // stochastically (coverage is what counts there) in their walk. The binary buffer marks a whole
        // texel for any strand, so thinning would change it.
        const float thin_px = light_thin_px();
        const uint32_t mode = settings_.hair ? hair_shadows_code(settings_) : FF_HAIR_SHADOWS_NONE;
        steps.push_back({"shadow.hair", [this, mode, thin_px](VkCommandBuffer cmd) {
                             shadow_.record_hair_depth(cmd, frame_, *gpu_, mode, thin_px);
                         }});
        if (mode == FF_HAIR_SHADOWS_DOM)
            steps.push_back({"shadow.opacity", [this, thin_px](VkCommandBuffer cmd) {
                                 shadow_.record_hair_opacity(cmd, frame_, *gpu_, thin_px);
                             }});
        steps.push_back({"shadow.composite", [this, mode](VkCommandBuffer cmd) { shadow_.record_composite(cmd, mode); }});
    }
    steps.push_back({"surface", [this, w, h](VkCommandBuffer cmd) {
                         surface_.record(cmd, frame_, *gpu_, shadow_.composite, shadow_.opacity, surface_color_,
                                         surface_depth_, w, h, std::max(settings_.surface_spp, 1u), settings_.surface_aa);
                     }});
    if (settings_.hair && lod_)
        steps.push_back({"lod", [this](VkCommandBuffer cmd) { lod_->record(cmd, frame_, *gpu_, settings_.lod_px); }});
    // Tiled visibility: the tiles' entries are counted first (of the draw list the level of detail made), so that the
    // frame can be cut into bands that fit, and so that shading skips the segments no tile holds (off screen, or
    // behind the hairless surface).
    if (tiles_)
        steps.push_back({"strands.bin", [this](VkCommandBuffer cmd) {
                             tiles_->record_count(cmd, frame_, *gpu_, hair_list(), surface_depth_, hair_method());
                         }});
    if (settings_.hair)
        steps.push_back({"strands.shade", [this](VkCommandBuffer cmd) {
                             strands_.record_shading(cmd, frame_, *gpu_, *camera_list(), shadow_.composite,
                                                     shadow_.opacity, light_thin_px(),
                                                     tiles_ ? &tiles_->tile_sets : nullptr);
                         }});
    return steps;
}

std::vector<Renderer::Step> Renderer::visibility_steps(const std::vector<TileBand>& tile_bands) {
    std::vector<Step> steps;
    const uint32_t method = hair_method();
    if (tiles_) {
        // Each band of tile rows: binned, sorted front to back (where order matters), resolved.
        const uint32_t vis = settings_.visibility == Visibility::mask ? FF_VIS_MASK : FF_VIS_INDEPENDENT;
        const uint32_t k = settings_.method == Method::blend ? settings_.max_per_pixel : 0xffffffffu;
        for (const TileBand& band : tile_bands) {
            steps.push_back({"strands.bin", [this, band, method](VkCommandBuffer cmd) {
                                 tiles_->record_bin(cmd, frame_, *gpu_, hair_list(), band, method);
                             }});
            // The sort orders each tile's front entries; the tiles that need more are sorted and resolved again.
            const bool sorted = TilePass::needs_sort(method);
            const uint32_t prefix = sorted ? settings_.tile_sort_prefix : 0;
            for (uint32_t run : {FF_TILES_FIRST, FF_TILES_REDO}) {
                if (run == FF_TILES_REDO && prefix == 0) break;
                if (sorted)
                    steps.push_back({"strands.sort", [this, band, method, run, prefix](VkCommandBuffer cmd) {
                                         tiles_->record_sort(cmd, hair_list(), band, method, run, prefix);
                                     }});
                steps.push_back({"strands.tile", [this, band, method, vis, k, run, prefix](VkCommandBuffer cmd) {
                                     tiles_->record_resolve(cmd, frame_, *gpu_, hair_list(), strands_.intensity,
                                                            surface_color_, surface_depth_, out_color_, out_depth_,
                                                            band, method, vis, k, run, prefix);
                                 }});
            }
        }
        return steps;
    }
    // Lists: bands_ horizontal bands of the image, each built and resolved on its own.
    const uint32_t h = scene_.camera.height;
    const ResolvePass::Lists lists{strands_.heads, strands_.nodes, strands_.stats, strands_.capacity, strands_.width};
    for (uint32_t b = 0; b < bands_; ++b) {
        const uint32_t y0 = uint32_t(uint64_t(b) * h / bands_), y1 = uint32_t(uint64_t(b + 1) * h / bands_);
        if (y0 == y1) continue;
        steps.push_back({"strands", [this, y0, y1, b, method](VkCommandBuffer cmd) {
                             strands_.record_band(cmd, frame_, *gpu_, hair_list(), surface_depth_, y0, y1, b, method);
                         }});
        steps.push_back({"resolve", [this, lists, y0, y1, b, method](VkCommandBuffer cmd) {
                             resolve_.record_band(cmd, frame_, surface_color_, surface_depth_, lists, out_color_,
                                                  out_depth_, y0, y1, b, method);
                         }});
    }
    return steps;
}

FrameImage Renderer::read_back(const vk::Buffer& color, const vk::Buffer& depth) const {
    FrameImage img;
    img.width = scene_.camera.width;
    img.height = scene_.camera.height;
    img.rgba.resize(size_t(img.width) * img.height);
    img.depth.resize(size_t(img.width) * img.height);
    vk::download(*ctx_, color, img.rgba.data(), img.rgba.size() * sizeof(glm::vec4));
    vk::download(*ctx_, depth, img.depth.data(), img.depth.size() * sizeof(float));
    return img;
}

Result<FrameImage> Renderer::render(FrameStats* stats, const std::function<void(uint32_t, uint32_t)>& progress,
                                    const std::function<bool(const char*)>& proceed) {
    const auto t0 = std::chrono::steady_clock::now();
    proceed_ = &proceed;
    struct Reset {
        const std::function<bool(const char*)>*& p;
        ~Reset() { p = nullptr; }
    } reset{proceed_};
    auto cancelled = [] { return std::unexpected(Error{"the frame was cancelled", true}); };
    const bool reference = settings_.method == Method::raytrace;
    // The reference traces its own BVH of triangles and segments, whatever the surface path.
    const uint32_t surfaces = !reference && surface_.ray_query ? FF_SURFACES_RAYQUERY : FF_SURFACES_BVH;
    gpu::GpuFrame f = make_frame(scene_, gpu_->bounds, gpu_->hair_bounds, settings_, surfaces);
    std::memcpy(frame_.mapped, &f, sizeof(f));
    PassTimes times;
    FrameImage img;
    VisibilityReport vis;
    if (reference) {
        if (!raytrace_) {
            FF_TRY(pass, RaytracePass::create(*ctx_, *gpu_, scene_.camera.width, scene_.camera.height));
            raytrace_ = std::move(pass);
        }
        // Batches of sample rows, each its own submission, with progress reported between them.
        const uint32_t n = uint32_t(std::lround(std::sqrt(double(settings_.raytrace_spp))));
        const uint32_t rows = raytrace_->batch_rows(n);
        for (uint32_t row0 = 0; row0 < n; row0 += rows) {
            const uint32_t count = std::min(rows, n - row0);
            if (!run_steps({{"raytrace", [this, n, row0, count](VkCommandBuffer cmd) {
                                 if (row0 == 0) raytrace_->record_clear(cmd);
                                 raytrace_->record_batch(cmd, frame_, *gpu_, n, row0, count);
                             }}},
                           times))
                return cancelled();
            if (progress) progress((row0 + count) * n, n * n);
        }
        img = read_back(raytrace_->accum, raytrace_->depth);
        // Box filter over the pixel's samples, then "over" the background (as the visibility passes do).
        const glm::vec4 bg = scene_.background;
        const float inv = 1.0f / float(n * n);
        for (glm::vec4& p : img.rgba) {
            p *= inv;
            p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * glm::vec3(bg) * bg.a, p.a + (1.0f - p.a) * bg.a);
        }
    } else {
        if (!run_steps(frame_steps(), times)) return cancelled();
        std::vector<TileBand> tile_bands;
        if (tiles_) {
            FF_TRY(planned, tiles_->plan(*ctx_));
            tile_bands = std::move(planned);
        }
        if (!run_steps(visibility_steps(tile_bands), times)) return cancelled();
        vis.bands = tiles_ ? uint32_t(tile_bands.size()) : bands_;
        // Lists: did a band overflow the node pool? Then split the frame finer and build the lists again
        // (shadows and surfaces are still valid). A single row that overflows is reported, not split.
        while (!tiles_) {
            const auto* counters = static_cast<const uint32_t*>(strands_.stats.mapped);
            uint64_t worst = 0;
            for (uint32_t b = 0; b < bands_; ++b)
                worst = std::max<uint64_t>(worst, counters[b * FF_STAT_COUNT + FF_STAT_FRAGMENTS]);
            const uint32_t h = scene_.camera.height;
            if (worst <= strands_.capacity || bands_ >= h) break;
            uint32_t next = uint32_t(std::min<uint64_t>(h, (uint64_t(bands_) * worst * 5 / 4) / strands_.capacity + 1));
            bands_ = std::max(next, bands_ + 1);
            ++vis.retries;
            if (!run_steps(visibility_steps({}), times)) return cancelled();
            vis.bands = bands_;
        }
        mesh_shadows_valid_ = settings_.cache_shadows;
        hair_shadows_valid_ = settings_.cache_shadows;
        img = read_back(out_color_, out_depth_);
    }
    if (stats) *stats = collect_stats(times, vis, t0);
    return img;
}

Result<DeepImage> Renderer::render_deep(FrameStats* stats, FrameImage* flat, FrameImage* hair, FrameImage* hairless) {
    if (settings_.visibility != Visibility::lists || settings_.method != Method::blend)
        return fail("--deep, --aovs: need the per-pixel fragment lists (--visibility lists, --method blend)");
    // The flat frame first: it settles the bands (a pool overflow splits the frame finer) and leaves the surface
    // layer; then each band's lists are built again and read back.
    FF_TRY(image, render(stats));
    if (flat) *flat = image;
    const uint32_t w = scene_.camera.width, h = scene_.camera.height;
    const size_t n = size_t(w) * h;
    std::vector<glm::vec4> surface(n);
    std::vector<float> surface_depth(n);
    vk::download(*ctx_, surface_color_, surface.data(), n * sizeof(glm::vec4));
    vk::download(*ctx_, surface_depth_, surface_depth.data(), n * sizeof(float));
    const glm::vec4 bg = scene_.background;
    const uint32_t k = settings_.max_per_pixel;

    DeepImage deep;
    deep.width = w;
    deep.height = h;
    deep.first.reserve(n + 1);
    for (FrameImage* layer : {hair, hairless})
        if (layer) *layer = FrameImage{w, h, std::vector<glm::vec4>(n, glm::vec4(0.0f)), {}};
    std::vector<uint32_t> heads;
    std::vector<gpu::GpuFragment> nodes;
    struct Frag {
        float depth;
        glm::vec4 ia;  // intensity, coverage A
    };
    std::vector<Frag> frags;
    const DrawList* list = hair_list();
    for (uint32_t b = 0; b < bands_; ++b) {
        const uint32_t y0 = uint32_t(uint64_t(b) * h / bands_), y1 = uint32_t(uint64_t(b + 1) * h / bands_);
        if (y0 == y1) continue;
        size_t stored = 0;
        if (list) {
            PassTimes times;
            if (!run_steps({{"strands", [this, y0, y1, b](VkCommandBuffer cmd) {
                                 strands_.record_band(cmd, frame_, *gpu_, hair_list(), surface_depth_, y0, y1, b,
                                                      hair_method());
                             }}},
                           times))
                return fail("the frame was cancelled");
            const auto* counters = static_cast<const uint32_t*>(strands_.stats.mapped);
            stored = std::min<size_t>(counters[b * FF_STAT_COUNT + FF_STAT_FRAGMENTS], strands_.capacity);
            heads.resize(size_t(y1 - y0) * w);
            vk::download(*ctx_, strands_.heads, heads.data(), heads.size() * 4, VkDeviceSize(y0) * w * 4);
            nodes.resize(stored);
            if (stored) vk::download(*ctx_, strands_.nodes, nodes.data(), stored * sizeof(gpu::GpuFragment));
        }
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                const size_t pix = size_t(y) * w + x;
                frags.clear();
                if (list)
                    for (uint32_t node = heads[size_t(y - y0) * w + x]; node != FF_NIL && node < stored &&
                                                                          frags.size() < stored;
                         node = nodes[node].next) {
                        const gpu::GpuFragment& f = nodes[node];
                        frags.push_back({f.depth, glm::vec4(glm::unpackHalf2x16(f.rg), glm::unpackHalf2x16(f.ba))});
                    }
                std::stable_sort(frags.begin(), frags.end(), [](const Frag& a, const Frag& c) { return a.depth < c.depth; });
                for (size_t i = 0; i < std::min<size_t>(frags.size(), k); ++i) {
                    const Frag& f = frags[i];
                    deep.samples.push_back({f.depth, f.depth, glm::vec4(glm::vec3(f.ia) * f.ia.w, f.ia.w)});
                }
                if (frags.size() > k) {  // the tail, merged as resolve.comp merges it
                    float t = 1.0f, wsum = 0.0f;
                    glm::vec3 c(0.0f);
                    for (size_t i = k; i < frags.size(); ++i) {
                        t *= 1.0f - frags[i].ia.w;
                        c += frags[i].ia.w * glm::vec3(frags[i].ia);
                        wsum += frags[i].ia.w;
                    }
                    if (wsum > 0.0f)
                        deep.samples.push_back({frags[k].depth, frags.back().depth,
                                                glm::vec4(c / wsum * (1.0f - t), 1.0f - t)});
                }
                if (hair) {  // the strand samples so far, "over" front to back
                    glm::vec4 acc(0.0f);
                    for (size_t i = deep.first.back(); i < deep.samples.size(); ++i)
                        acc += (1.0f - acc.a) * deep.samples[i].rgba;
                    hair->rgba[pix] = acc;
                }
                const glm::vec4 p = surface[pix];
                if (hairless) hairless->rgba[pix] = p + (1.0f - p.a) * glm::vec4(glm::vec3(bg) * bg.a, bg.a);
                if (p != glm::vec4(0.0f))
                    deep.samples.push_back({surface_depth[pix], surface_depth[pix], p});
                if (bg.a > 0.0f) {
                    const float far = std::numeric_limits<float>::max();
                    deep.samples.push_back({far, far, glm::vec4(glm::vec3(bg) * bg.a, bg.a)});
                }
                deep.first.push_back(uint32_t(deep.samples.size()));
            }
    }
    return deep;
}

FrameStats Renderer::collect_stats(const PassTimes& times, const VisibilityReport& vis,
                                   std::chrono::steady_clock::time_point t0) const {
    FrameStats s;
    const bool reference = settings_.method == Method::raytrace;
    s.device = ctx_->device_name;
    s.surface_path = !reference && surface_.ray_query ? "rayquery" : "bvh";
    s.passes = times.passes;
    for (auto& [name, ms] : times.passes) s.gpu_ms += ms;
    s.width = scene_.camera.width;
    s.height = scene_.camera.height;
    s.triangles = gpu_->triangle_count;
    s.strands = gpu_->strand_count;
    s.segments = gpu_->segment_count;
    s.device_bytes = ctx_->device_memory_bytes();
    s.device_allocations = ctx_->device_allocations();
    if (!reference) {
        s.retries = vis.retries;
        s.bands = vis.bands;
        switch (settings_.visibility) {
            case Visibility::mask: s.visibility = "mask"; break;
            case Visibility::independent: s.visibility = "independent"; break;
            case Visibility::lists: s.visibility = "lists"; break;
        }
        s.surface_refined = surface_.refined_pixels();
        if (settings_.hair && gpu_->segment_count > 0)  // (else no shading ran)
            std::tie(s.points_relit, s.points_shaded) = strands_.shaded_points(*ctx_);
        if (lod_ && settings_.hair) {
            LodCounts c = lod_->counts();
            s.lod_strands = c.strands;
            s.lod_culled = c.culled;
            s.lod_thinned = c.thinned;
            s.lod_segments = c.segments;
            s.lod_simplified = c.simplified;
        } else {
            s.lod_strands = gpu_->drawn_strand_count;
            s.lod_segments = gpu_->segment_count;
        }
        if (tiles_) {
            const uint32_t* c = tiles_->counters();
            s.fragments = c[FF_STAT_FRAGMENTS];
            s.depth_culled = c[FF_STAT_DEPTH_CULLED];
            s.pixel_overflow = c[FF_STAT_PIXEL_OVERFLOW];
            s.tiles = c[FF_STAT_TILES];
            s.tile_entries = c[FF_STAT_TILE_ENTRIES];
            s.tile_batches = c[FF_STAT_BATCHES];
            s.pixels_done = c[FF_STAT_PIXELS_DONE];
            s.tiles_done = c[FF_STAT_TILES_DONE];
            s.hidden = c[FF_STAT_HIDDEN];
            s.entry_overflow = c[FF_STAT_ENTRY_OVERFLOW];
            s.tiles_redone = c[FF_STAT_TILES_REDONE];
            s.entries_occluded = c[FF_STAT_ENTRIES_OCCLUDED];
            s.pool_bytes = tiles_->entries.size;
            s.visibility_bytes = tiles_->bytes();
        } else {
            s.pool_bytes = strands_.nodes.size;
            s.visibility_bytes = strands_.nodes.size + strands_.heads.size + strands_.stats.size;
            const auto* counters = static_cast<const uint32_t*>(strands_.stats.mapped);
            for (uint32_t b = 0; b < bands_; ++b) {
                const uint32_t* c = counters + b * FF_STAT_COUNT;
                s.fragments += std::min<uint64_t>(c[FF_STAT_FRAGMENTS], strands_.capacity);
                s.pool_overflow += c[FF_STAT_POOL_OVERFLOW];
                s.pixel_overflow += c[FF_STAT_PIXEL_OVERFLOW];
                s.depth_culled += c[FF_STAT_DEPTH_CULLED];
                s.max_list = std::max<uint64_t>(s.max_list, c[FF_STAT_MAX_LIST]);
            }
        }
    }
    s.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return s;
}

const DrawList* Renderer::hair_list() const { return settings_.hair ? camera_list() : nullptr; }

}  // namespace ff
