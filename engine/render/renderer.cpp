#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "render/frame_constants.h"
#include "render/options.h"

namespace ff {

bool Renderer::use_ray_query(const vk::Context& ctx, const RenderSettings& settings) {
    // validate() has refused rayquery on a device without it.
    return settings.surfaces != SurfacePath::bvh && ctx.has_ray_query;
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
                                                   const RenderSettings& settings) {
    if (auto ok = validate(settings, ctx, uint32_t(scene.lights.size())); !ok) return std::unexpected(ok.error());
    FF_TRY(gpu, upload_scene(ctx, geometry, use_ray_query(ctx, settings), settings.spatial_order));
    return create(ctx, scene, std::make_shared<const GpuScene>(std::move(gpu)), settings);
}

Result<std::unique_ptr<Renderer>> Renderer::create(vk::Context& ctx, const Scene& scene,
                                                   std::shared_ptr<const GpuScene> gpu, const RenderSettings& settings) {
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
    FF_TRY(surface, SurfacePass::create(ctx, rq));
    r->surface_ = std::move(surface);
    const bool lists = settings.visibility == Visibility::lists;
    FF_TRY(strands, StrandPass::create(ctx, w, h, settings.fragment_budget, h, lists));
    r->strands_ = std::move(strands);
    if (!lists) {
        FF_TRY(tiles, TilePass::create(ctx, w, h, settings.fragment_budget));
        r->tiles_ = std::move(tiles);
    }
    if (auto ok = r->strands_.reserve_points(ctx, r->gpu_->point_count); !ok) return std::unexpected(ok.error());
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

uint32_t Renderer::hair_method() const {
    switch (settings_.method) {
        case Method::unsorted: return FF_HAIR_UNSORTED;
        case Method::zbuffer: return FF_HAIR_ZBUFFER;
        case Method::wboit: return FF_HAIR_WBOIT;
        default: return FF_HAIR_BLEND;
    }
}

Result<FrameImage> Renderer::render_reference(FrameStats* stats,
                                             const std::function<void(uint32_t, uint32_t)>& progress) {
    auto t0 = std::chrono::steady_clock::now();
    const uint32_t w = scene_.camera.width, h = scene_.camera.height;
    if (!raytrace_) {
        FF_TRY(pass, RaytracePass::create(*ctx_, *gpu_, w, h));
        raytrace_ = std::move(pass);
    }
    gpu::GpuFrame f = make_frame(scene_, gpu_->bounds, gpu_->hair_bounds, settings_, FF_SURFACES_BVH);
    std::memcpy(frame_.mapped, &f, sizeof(f));
    uint32_t n = uint32_t(std::lround(std::sqrt(double(settings_.raytrace_spp))));
    raytrace_->render(*ctx_, timer_, frame_, *gpu_, n, progress);
    std::vector<std::pair<std::string, double>> passes;
    double total = 0.0;
    for (auto& [name, ms] : timer_.results()) total += ms;
    passes.emplace_back("raytrace", total);

    FrameImage img;
    img.width = w;
    img.height = h;
    img.rgba.resize(size_t(w) * h);
    img.depth.resize(size_t(w) * h);
    vk::download(*ctx_, raytrace_->accum, img.rgba.data(), img.rgba.size() * sizeof(glm::vec4));
    vk::download(*ctx_, raytrace_->depth, img.depth.data(), img.depth.size() * sizeof(float));
    // Box filter over the pixel's samples, then "over" the background (as the resolve pass does).
    const glm::vec4 bg = scene_.background;
    const float inv = 1.0f / float(n * n);
    for (glm::vec4& p : img.rgba) {
        p *= inv;
        p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * glm::vec3(bg) * bg.a, p.a + (1.0f - p.a) * bg.a);
    }
    if (stats) {
        *stats = FrameStats{};
        stats->device = ctx_->device_name;
        stats->surface_path = "bvh";
        stats->passes = passes;
        stats->gpu_ms = total;
        stats->width = w;
        stats->height = h;
        stats->triangles = gpu_->triangle_count;
        stats->strands = gpu_->strand_count;
        stats->segments = gpu_->segment_count;
        stats->device_bytes = ctx_->device_memory_bytes();
        stats->device_allocations = ctx_->device_allocations();
        stats->wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    return img;
}

Result<FrameImage> Renderer::render(FrameStats* stats, const std::function<void(uint32_t, uint32_t)>& progress) {
    if (settings_.method == Method::raytrace) return render_reference(stats, progress);
    auto t0 = std::chrono::steady_clock::now();
    const uint32_t w = scene_.camera.width, h = scene_.camera.height;
    gpu::GpuFrame f = make_frame(scene_, gpu_->bounds, gpu_->hair_bounds, settings_, surface_.ray_query ? FF_SURFACES_RAYQUERY : FF_SURFACES_BVH);
    std::memcpy(frame_.mapped, &f, sizeof(f));

    // A frame is a list of steps. On a GPU they go into one submission, timed by timestamps. On a
    // CPU device (lavapipe) timestamps do not bracket a pass's work (it may still run when the next
    // timestamp is written), so each step is its own submission, timed on the host.
    using Step = std::pair<const char*, std::function<void(VkCommandBuffer)>>;
    const bool host_timed = ctx_->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    std::map<std::string, double> ms;
    std::vector<std::string> order;
    auto add = [&](const std::string& name, double t) {
        if (!ms.count(name)) order.push_back(name);
        ms[name] += t;
    };
    auto run_steps = [&](const std::vector<Step>& steps) {
        if (!host_timed) {
            ctx_->run([&](VkCommandBuffer cmd) {
                timer_.begin_frame(cmd);
                for (auto& st : steps) st.second(cmd);
            });
            for (auto& [name, t] : timer_.results()) add(name, t);
            return;
        }
        for (auto& st : steps) {
            auto s0 = std::chrono::steady_clock::now();
            ctx_->run([&](VkCommandBuffer cmd) {
                timer_.begin_frame(cmd);
                st.second(cmd);
            });
            add(st.first, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count());
        }
    };
    auto band_steps = [&](std::vector<Step>& steps) {
        for (uint32_t b = 0; b < bands_; ++b) {
            uint32_t y0 = uint32_t(uint64_t(b) * h / bands_), y1 = uint32_t(uint64_t(b + 1) * h / bands_);
            if (y0 == y1) continue;
            steps.push_back({"strands", [this, y0, y1, b](VkCommandBuffer cmd) {
                                 timer_.begin(cmd, "strands");
                                 strands_.record_band(cmd, frame_, *gpu_, settings_.hair ? camera_list() : nullptr,
                                                      surface_depth_, y0, y1, b, hair_method());
                                 timer_.end(cmd);
                             }});
            steps.push_back({"resolve", [this, y0, y1, b](VkCommandBuffer cmd) {
                                 timer_.begin(cmd, "resolve");
                                 resolve_.record_band(cmd, frame_, surface_color_, surface_depth_, strands_, out_color_,
                                                      out_depth_, y0, y1, b, hair_method());
                                 timer_.end(cmd);
                             }});
        }
    };

    // Shadow buffers depend on the lights and the geometry, not on the camera: they are made on the
    // first frame and kept unless settings.cache_shadows is off (a Renderer's scene and settings do
    // not change; the viewer makes a new one when they do).
    std::vector<Step> steps;
    const bool dom = settings_.hair_shadow_mode == HairShadowMode::dom;
    if (!mesh_shadows_valid_)
        steps.push_back({"shadow.mesh", [&](VkCommandBuffer cmd) { shadow_.record_mesh(cmd, timer_, frame_, *gpu_); }});
    if (!hair_shadows_valid_) {
        // The light views draw every strand; with level of detail the deep opacity maps thin them
        // stochastically (coverage is what counts there) in their walk. The binary buffer marks a
        // whole texel for any strand, so thinning would change it.
        const float thin_px = lod_ && dom ? settings_.lod_px : 0.0f;
        const uint32_t hair_mode = settings_.hair ? hair_shadows_code(settings_) : FF_HAIR_SHADOWS_NONE;
        // (The steps run after this block: its locals are captured by value.)
        steps.push_back({"shadow.hair", [&, hair_mode, thin_px](VkCommandBuffer cmd) {
                             shadow_.record_hair_depth(cmd, timer_, frame_, *gpu_, hair_mode, thin_px);
                         }});
        if (hair_mode == FF_HAIR_SHADOWS_DOM)
            steps.push_back({"shadow.opacity", [&, thin_px](VkCommandBuffer cmd) {
                                 shadow_.record_hair_opacity(cmd, timer_, frame_, *gpu_, thin_px);
                             }});
        steps.push_back({"shadow.composite", [&, hair_mode](VkCommandBuffer cmd) {
                             shadow_.record_composite(cmd, timer_, hair_mode);
                         }});
    }
    steps.push_back({"surface", [&](VkCommandBuffer cmd) {
                         surface_.record(cmd, timer_, frame_, *gpu_, shadow_, surface_color_, surface_depth_, w, h);
                     }});
    if (settings_.hair) {
        if (lod_)
            steps.push_back({"lod", [&](VkCommandBuffer cmd) {
                                 timer_.begin(cmd, "lod");
                                 lod_->record(cmd, frame_, *gpu_, settings_.lod_px);
                                 timer_.end(cmd);
                             }});
        steps.push_back({"strands.shade", [&](VkCommandBuffer cmd) {
                             timer_.begin(cmd, "strands.shade");
                             strands_.record_shading(cmd, frame_, *gpu_, *camera_list(), shadow_);
                             timer_.end(cmd);
                         }});
    }
    const DrawList* hair_list = settings_.hair ? camera_list() : nullptr;
    std::vector<TileBand> tile_bands;
    if (tiles_) {
        // Tiled visibility: count the tiles' entries, cut the frame into bands that fit (one when the
        // budget allows), then bin and resolve each band.
        steps.push_back({"strands.bin", [&](VkCommandBuffer cmd) {
                             timer_.begin(cmd, "strands.bin");
                             tiles_->record_count(cmd, frame_, *gpu_, hair_list, hair_method());
                             timer_.end(cmd);
                         }});
        run_steps(steps);
        steps.clear();
        FF_TRY(planned, tiles_->plan(*ctx_));
        tile_bands = std::move(planned);
        const uint32_t vis = settings_.visibility == Visibility::mask ? FF_VIS_MASK : FF_VIS_INDEPENDENT;
        const uint32_t k = settings_.method == Method::blend ? settings_.max_per_pixel : 0xffffffffu;
        const uint32_t method = hair_method();
        for (const TileBand& band : tile_bands) {
            steps.push_back({"strands.bin", [&, band](VkCommandBuffer cmd) {
                                 timer_.begin(cmd, "strands.bin");
                                 tiles_->record_bin(cmd, frame_, *gpu_, hair_list, band, method);
                                 timer_.end(cmd);
                             }});
            if (TilePass::needs_sort(method))
                steps.push_back({"strands.sort", [&, band](VkCommandBuffer cmd) {
                                     timer_.begin(cmd, "strands.sort");
                                     tiles_->record_sort(cmd, hair_list, band, method);
                                     timer_.end(cmd);
                                 }});
            steps.push_back({"strands.tile", [&, band](VkCommandBuffer cmd) {
                                 timer_.begin(cmd, "strands.tile");
                                 tiles_->record_resolve(cmd, frame_, *gpu_, hair_list, strands_.intensity,
                                                        surface_color_, surface_depth_, out_color_, out_depth_, band,
                                                        method, vis, k);
                                 timer_.end(cmd);
                             }});
        }
    } else {
        band_steps(steps);
    }
    run_steps(steps);
    mesh_shadows_valid_ = settings_.cache_shadows;
    hair_shadows_valid_ = settings_.cache_shadows;

    // Did a band overflow the node pool? Then split the frame finer and build the lists again
    // (shadows and surfaces are still valid). A single row that overflows is reported, not split.
    auto* counters = tiles_ ? nullptr : static_cast<const uint32_t*>(strands_.stats.mapped);
    uint32_t retries = 0;
    while (!tiles_) {
        uint64_t worst = 0;
        for (uint32_t b = 0; b < bands_; ++b) worst = std::max<uint64_t>(worst, counters[b * FF_STAT_COUNT + FF_STAT_FRAGMENTS]);
        if (worst <= strands_.capacity || bands_ >= h) break;
        uint32_t next = uint32_t(std::min<uint64_t>(h, (uint64_t(bands_) * worst * 5 / 4) / strands_.capacity + 1));
        bands_ = std::max(next, bands_ + 1);
        ++retries;
        std::vector<Step> again;
        band_steps(again);
        run_steps(again);
    }

    FrameImage img;
    img.width = w;
    img.height = h;
    img.rgba.resize(size_t(w) * h);
    img.depth.resize(size_t(w) * h);
    vk::download(*ctx_, out_color_, img.rgba.data(), img.rgba.size() * sizeof(glm::vec4));
    vk::download(*ctx_, out_depth_, img.depth.data(), img.depth.size() * sizeof(float));

    if (stats) {
        *stats = FrameStats{};
        stats->device = ctx_->device_name;
        stats->surface_path = surface_.ray_query ? "rayquery" : "bvh";
        for (auto& name : order) {
            stats->passes.emplace_back(name, ms[name]);
            stats->gpu_ms += ms[name];
        }
        stats->width = w;
        stats->height = h;
        stats->triangles = gpu_->triangle_count;
        stats->strands = gpu_->strand_count;
        stats->segments = gpu_->segment_count;
        stats->device_bytes = ctx_->device_memory_bytes();
        stats->device_allocations = ctx_->device_allocations();
        stats->retries = retries;
        switch (settings_.visibility) {
            case Visibility::mask: stats->visibility = "mask"; break;
            case Visibility::independent: stats->visibility = "independent"; break;
            case Visibility::lists: stats->visibility = "lists"; break;
        }
        if (lod_ && settings_.hair) {
            LodCounts c = lod_->counts();
            stats->lod_strands = c.strands;
            stats->lod_culled = c.culled;
            stats->lod_thinned = c.thinned;
            stats->lod_segments = c.segments;
            stats->lod_simplified = c.simplified;
        } else {
            stats->lod_strands = gpu_->drawn_strand_count;
            stats->lod_segments = gpu_->segment_count;
        }
        if (tiles_) {
            const uint32_t* c = tiles_->counters();
            stats->bands = uint32_t(tile_bands.size());
            stats->fragments = c[FF_STAT_FRAGMENTS];
            stats->depth_culled = c[FF_STAT_DEPTH_CULLED];
            stats->pixel_overflow = c[FF_STAT_PIXEL_OVERFLOW];
            stats->tiles = c[FF_STAT_TILES];
            stats->tile_entries = c[FF_STAT_TILE_ENTRIES];
            stats->tile_batches = c[FF_STAT_BATCHES];
            stats->pixels_done = c[FF_STAT_PIXELS_DONE];
            stats->tiles_done = c[FF_STAT_TILES_DONE];
            stats->hidden = c[FF_STAT_HIDDEN];
            stats->entry_overflow = c[FF_STAT_ENTRY_OVERFLOW];
            stats->pool_bytes = tiles_->entries.size;
            stats->visibility_bytes = tiles_->bytes();
        } else {
            stats->bands = bands_;
            stats->pool_bytes = strands_.nodes.size;
            stats->visibility_bytes = strands_.nodes.size + strands_.heads.size + strands_.stats.size;
        }
        for (uint32_t b = 0; counters && b < bands_; ++b) {
            const uint32_t* c = counters + b * FF_STAT_COUNT;
            stats->fragments += std::min<uint64_t>(c[FF_STAT_FRAGMENTS], strands_.capacity);
            stats->pool_overflow += c[FF_STAT_POOL_OVERFLOW];
            stats->pixel_overflow += c[FF_STAT_PIXEL_OVERFLOW];
            stats->depth_culled += c[FF_STAT_DEPTH_CULLED];
            stats->max_list = std::max<uint64_t>(stats->max_list, c[FF_STAT_MAX_LIST]);
        }
        stats->wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    return img;
}

}  // namespace ff
