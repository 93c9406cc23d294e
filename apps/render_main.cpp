// filiform-render: renders a scene file (or the built-in default scene) headless to PNG or EXR.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>

#include <unistd.h>

#include "core/text.h"
#include "command_line.h"
#include "io/image_io.h"
#include "render/frame_stats.h"
#include "render/renderer.h"
#include "scene/animation.h"
#include "scene/scene_geometry.h"
#include "sequence.h"
#include "vk/context.h"

using namespace ff;

namespace {

// What moved between two frames' lights: nothing, only colours and intensities (the shadow buffers stay), or
// where they are or point (the shadow buffers are made again).
enum class LightChange { none, shading, shadows };
LightChange light_change(const std::vector<LightDesc>& a, const std::vector<LightDesc>& b) {
    LightChange c = LightChange::none;
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].position != b[i].position || a[i].direction != b[i].direction || a[i].cone_deg != b[i].cone_deg)
            return LightChange::shadows;
        if (a[i].color != b[i].color || a[i].intensity != b[i].intensity) c = LightChange::shading;
    }
    return c;
}

// The files a frame's meshes and strands come from: the same lists mean the same geometry (generators do not
// change from frame to frame).
std::vector<std::string> mesh_files(const Scene& s) {
    std::vector<std::string> files;
    for (const MeshDesc& m : s.meshes) files.push_back(m.file.string());
    return files;
}
std::vector<std::string> hair_files(const Scene& s) {
    std::vector<std::string> files;
    for (const HairDesc& h : s.hair) files.push_back(h.file.string());
    return files;
}

// --frame-range: every frame of `frames` rendered and written to `pattern` resolved for it, with a line per
// frame. Caches follow what changed: the geometry is loaded and uploaded again only when a frame's files differ
// from the last frame's (the meshes' buffers, BVH and acceleration structures kept when only strand files
// changed), the renderer (and with it the shadow buffers) is made again only when the geometry or the lights
// changed; a camera move only moves the camera. A failed frame is reported, leaves no file, and the others are
// still rendered. Returns the exit status.
int render_sequence(vk::Context& ctx, const Scene& scene, const CommandLine& cl, const std::vector<int64_t>& frames) {
    auto say = [&](const std::string& line) {
        if (!cl.quiet) std::fprintf(stderr, "%s\n", line.c_str());
    };
    std::shared_ptr<GpuScene> gpu;  // shared with the renderer, which is dropped before the scene changes
    std::vector<std::string> gpu_meshes, gpu_hair;
    std::unique_ptr<Renderer> renderer;
    std::vector<LightDesc> renderer_lights;
    std::vector<int64_t> failed;
    size_t rendered = 0, skipped = 0;
    const auto t_all = std::chrono::steady_clock::now();
    for (size_t i = 0; i < frames.size(); ++i) {
        const int64_t frame = frames[i];
        const std::string out = format_frame(cl.output, frame);
        const std::string tag =
            "frame " + std::to_string(frame) + " [" + std::to_string(i + 1) + "/" + std::to_string(frames.size()) + "]";
        if (cl.skip_existing && std::filesystem::exists(out)) {
            say(tag + ": " + out + " exists, skipped");
            ++skipped;
            continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        Scene at = scene_at_frame(scene, frame);
        if (cl.width) at.camera.width = *cl.width;
        if (cl.height) at.camera.height = *cl.height;
        std::string made;  // what this frame made again, for its line
        auto done = [&]() -> Result<void> {
            std::vector<std::string> meshes = mesh_files(at), hair = hair_files(at);
            if (!gpu || meshes != gpu_meshes || hair != gpu_hair) {
                renderer.reset();
                // The old strands' buffers go before the new ones are made; the meshes' stay if they are the same.
                const bool keep_meshes = gpu && meshes == gpu_meshes;
                if (!keep_meshes) gpu.reset();
                FF_TRY(geometry, load_geometry(at, [&](const std::string& s) { say("  " + s); }));
                FF_TRY(up, upload_scene(ctx, geometry, Renderer::use_ray_query(ctx, cl.settings),
                                        cl.settings.spatial_order, keep_meshes ? gpu.get() : nullptr));
                gpu = std::make_shared<GpuScene>(std::move(up));
                made = keep_meshes ? "strands" : "geometry";
                gpu_meshes = std::move(meshes);
                gpu_hair = std::move(hair);
            }
            if (!renderer) {
                FF_TRY(r, Renderer::create(ctx, at, gpu, cl.settings));
                renderer = std::move(r);
                made += made.empty() ? "shadow buffers" : ", shadow buffers";
            } else {
                const LightChange change = light_change(at.lights, renderer_lights);
                if (change != LightChange::none) renderer->set_lights(at.lights);
                if (change == LightChange::shadows) made = "shadow buffers";
                renderer->set_camera(at.camera);
            }
            renderer_lights = at.lights;
            if (cl.deep) {
                FF_TRY(deep, renderer->render_deep());
                FF_TRY(staged, stage_deep(out, deep));
                return staged.commit();
            }
            if (cl.aovs) {
                FrameImage flat, hair, hairless;
                FF_TRY(deep, renderer->render_deep(nullptr, &flat, &hair, &hairless));
                FF_TRY(staged, stage_frame(out, flat, {{"hair", &hair}, {"hairless", &hairless}}));
                return staged.commit();
            }
            FF_TRY(image, renderer->render());
            FF_TRY(staged, stage_frame(out, image));
            return staged.commit();
        }();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!done) {
            std::fprintf(stderr, "filiform-render: error: %s: %s\n", tag.c_str(), done.error().message.c_str());
            failed.push_back(frame);
            gpu.reset();  // a frame's failure may have been its geometry: the next frame loads its own
            renderer.reset();
            continue;
        }
        ++rendered;
        char line[64];
        std::snprintf(line, sizeof line, ": %.2f s", s);
        say(tag + line + (made.empty() ? "" : " (new " + made + ")") + " -> " + out);
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    char summary[160];
    std::snprintf(summary, sizeof summary, "%zu frame(s) rendered, %zu skipped, %zu failed in %.1f s", rendered,
                  skipped, failed.size(), total);
    if (!failed.empty()) {
        std::string list;
        for (int64_t f : failed) list += (list.empty() ? "" : ", ") + std::to_string(f);
        std::fprintf(stderr, "filiform-render: error: %s; failed frame(s): %s\n", summary, list.c_str());
        return 1;
    }
    say(summary);
    if (ctx.validation_messages() > 0) {
        std::fprintf(stderr, "filiform-render: %u validation message(s)\n", ctx.validation_messages());
        return 3;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // Start-up, reported apart from the frames (--stats "startup_ms"): what a one-shot run pays before and around
    // its first frame. Shaders are compiled on first use on lavapipe, so the first frame carries their cost.
    const auto t_start = std::chrono::steady_clock::now();
    auto since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    };
    std::vector<std::pair<std::string, double>> startup;
    auto parsed_options = parse_command_line(App::render, std::span<const char* const>(argv + 1, size_t(argc > 0 ? argc - 1 : 0)));
    if (!parsed_options) {
        std::fprintf(stderr, "filiform-render: error: %s\n", parsed_options.error().message.c_str());
        return 2;
    }
    if (parsed_options->help) {
        std::fputs(usage(App::render).c_str(), stdout);
        return 0;
    }
    const CommandLine& cl = *parsed_options;
    const auto& [scene_path, settings, quiet, validation, frames, output, stats_path, width, height] =
        std::tie(cl.scene_path, cl.settings, cl.quiet, cl.validation, cl.frames, cl.output, cl.stats_path, cl.width,
                 cl.height);
    auto say = [&](const std::string& s) {
        if (!quiet) std::fprintf(stderr, "%s\n", s.c_str());
    };
    auto error = [&](const Error& e) {
        std::fprintf(stderr, "filiform-render: error: %s\n", e.message.c_str());
        return 1;
    };

    Scene scene;
    if (scene_path.empty()) {
        scene = default_scene();
        say("scene: built-in default (a head of hair over a ground plane, spot light)");
    } else {
        auto parsed = load_scene_file(scene_path);
        if (!parsed) return error(parsed.error());
        for (auto& w : parsed->warnings) std::fprintf(stderr, "filiform-render: warning: %s\n", w.c_str());
        scene = std::move(parsed->scene);
        say("scene: " + scene_path);
    }
    if (width) scene.camera.width = *width;
    if (height) scene.camera.height = *height;

    // The frames: one (the scene's first) without --frame-range; with --slurm-array, this task's chunk.
    std::vector<int64_t> sequence;
    if (cl.frame_range) {
        FrameRange range = *cl.frame_range;
        if (range.from_scene) {
            auto own = scene_frame_range(scene);
            if (!own)
                return error({"--frame-range scene: " + (scene_path.empty() ? std::string("the built-in scene") : scene_path) +
                              " has no camera or light keys and no turntable to take a range from (give A-B)"});
            range.first = own->first;
            range.last = own->second;
            say("frames " + std::to_string(range.first) + "-" + std::to_string(range.last) + " (the scene's own)");
        }
        sequence = range.frames();
        if (sequence.size() > 1 && !has_frame_pattern(output))
            return error({"--output: " + quote_value(output) + " has no frame pattern for a range of " +
                          std::to_string(sequence.size()) + " frames (e.g. out.%04d.exr)"});
        if (cl.slurm_array) {
            auto chunk = slurm_array_chunk(sequence, [](const char* name) { return std::getenv(name); });
            if (!chunk) return error(chunk.error());
            sequence = std::move(*chunk);
            if (!quiet)
                std::fprintf(stderr, "slurm array task %s: %zu frame(s)%s\n", std::getenv("SLURM_ARRAY_TASK_ID"),
                             sequence.size(), sequence.empty() ? " (more tasks than frames)" : "");
        }
    }
    // Every output is checked before any work, so that a bad --stats path does not cost a render, and is
    // written under a temporary name and moved into place with the others at the end: all outputs or none.
    const std::string first_output = format_frame(output, sequence.empty() ? 1 : sequence.front());
    if (auto ok = check_frame_path(first_output); !ok) return error({"--output: " + ok.error().message});
    if (!stats_path.empty()) {
        if (auto ok = check_output_path(stats_path); !ok) return error({"--stats: " + ok.error().message});
        std::error_code ec1, ec2;
        if (std::filesystem::weakly_canonical(stats_path, ec1) == std::filesystem::weakly_canonical(output, ec2))
            return error({"--stats: " + stats_path + " is also the --output image"});
    }


    // The device first, so that an image it cannot hold is refused before the geometry is loaded; the error
    // names the size as the user gave it.
    vk::ContextOptions opts;
    opts.validation = validation;
    startup.emplace_back("scene_file", since(t_start));
    auto t_step = std::chrono::steady_clock::now();
    auto ctx = vk::Context::create(opts);
    startup.emplace_back("device", since(t_step));
    if (!ctx) return error(ctx.error());
    {
        const std::string in_scene = (scene_path.empty() ? std::string("built-in scene") : scene_path) + ": camera.";
        auto ok = check_image_size(**ctx, scene.camera.width, scene.camera.height,
                                   width ? std::string("--width") : in_scene + "width",
                                   height ? std::string("--height") : in_scene + "height");
        if (!ok) return error(ok.error());
    }

    if (cl.frame_range) return render_sequence(**ctx, scene, cl, sequence);
    const int64_t still_frame = first_frame(scene);
    scene = scene_at_frame(scene, still_frame);
    const std::string still_output = format_frame(output, still_frame);

    t_step = std::chrono::steady_clock::now();
    auto geometry = load_geometry(scene, [&](const std::string& s) { say("  " + s); });
    if (!geometry) return error(geometry.error());
    startup.emplace_back("geometry", since(t_step));
    t_step = std::chrono::steady_clock::now();
    auto renderer = Renderer::create(**ctx, scene, *geometry, settings);
    startup.emplace_back("upload_and_pipelines", since(t_step));
    if (!renderer) return error(renderer.error());
    say("device: " + (*ctx)->device_name + ", surfaces: " + ((*renderer)->ray_query() ? "ray queries" : "compute BVH") +
        (settings.surfaces == SurfacePath::automatic ? " (auto)" : ""));
    say("scene: " + std::to_string(geometry->triangle_count()) + " triangles, " +
        std::to_string(geometry->strands.strand_count()) + " strands, " +
        std::to_string(geometry->strands.segment_count()) + " segments; " + std::to_string(scene.camera.width) + "x" +
        std::to_string(scene.camera.height));

    // With several frames the first is a warm-up (lavapipe compiles shaders on first use) and the
    // reported times are the per-pass medians of the others.
    FrameStats stats;
    std::vector<FrameStats> runs;
    Result<FrameImage> image = fail("no frame rendered");
    for (uint32_t i = 0; i < frames; ++i) {
        if (frames > 1 && !quiet) std::fprintf(stderr, isatty(2) ? "\rframe %u/%u" : "frame %u/%u\n", i + 1, frames);
        auto progress = [&](uint32_t done, uint32_t total) {
            if (quiet) return;
            std::fprintf(stderr, isatty(2) ? "\r  raytrace: %u/%u samples per pixel" : "  raytrace: %u/%u samples per pixel\n",
                         done, total);
            if (isatty(2) && done == total) std::fprintf(stderr, "\n");
        };
        image = (*renderer)->render(&stats, progress);
        if (!image) return error(image.error());
        if (i == 0) {
            startup.emplace_back("first_frame", stats.wall_ms);
            startup.emplace_back("to_first_image", since(t_start));
        }
        if (i > 0 || frames == 1) runs.push_back(stats);
    }
    if (frames > 1 && isatty(2) && !quiet) std::fprintf(stderr, "\n");
    stats = median_stats(runs);
    stats.startup = startup;
    if ((*ctx)->validation_messages() > 0)
        std::fprintf(stderr, "filiform-render: %u validation message(s)\n", (*ctx)->validation_messages());

    for (auto& [name, ms] : stats.passes) say("  " + name + ": " + std::to_string(ms) + " ms");
    say("  gpu total: " + std::to_string(stats.gpu_ms) + " ms, wall " + std::to_string(stats.wall_ms) + " ms");
    {
        std::string line = "  start-up:";
        for (auto& [name, ms] : startup) line += " " + name + " " + std::to_string(int(std::lround(ms))) + " ms,";
        line.pop_back();
        say(line);
    }
    if (stats.segments > 0 && settings.lod && settings.hair && settings.method != Method::raytrace)
        say("  lod: camera " + std::to_string(stats.lod_strands) + " strands / " + std::to_string(stats.lod_segments) +
            " segments drawn, " + std::to_string(stats.lod_culled) + " culled, " + std::to_string(stats.lod_thinned) +
            " thinned, " + std::to_string(stats.lod_simplified) + " segments simplified away; lights: " +
            (settings.hair_shadows && settings.hair_shadow_mode == HairShadowMode::dom
                 ? std::string("every strand, thinned in the deep-opacity walk")
                 : std::string("full detail (the binary buffer is not coverage-based)")));
    if (stats.segments > 0 && settings.hair && settings.method != Method::raytrace)
        say("  shading: " + std::to_string(stats.points_shaded) + " points shaded" +
            (stats.visibility != "lists" ? std::string(" (those of drawn segments in some tile)") : std::string()) +
            ", " + std::to_string(stats.points_relit) + " of them with their shadows looked up, the others' kept" +
            (runs.size() > 1 ? " (the last frame)" : ""));
    if (stats.segments > 0 && stats.visibility != "lists" && settings.method != Method::raytrace) {
        say("  tiles: " + std::to_string(stats.tile_entries) + " entries in " + std::to_string(stats.tiles) +
            " tiles (" + std::to_string(stats.pool_bytes >> 20) + " MiB, " + std::to_string(stats.bands) +
            " band(s), " + std::to_string(stats.tile_batches) + " batches); " + std::to_string(stats.fragments) +
            " fragments, " + std::to_string(stats.depth_culled) + " behind surfaces, " + std::to_string(stats.hidden) +
            " hidden; " + std::to_string(stats.pixels_done) + " pixels and " + std::to_string(stats.tiles_done) +
            " tiles stopped early");
        if (stats.entry_overflow)
            std::fprintf(stderr, "filiform-render: warning: %llu tile entr(ies) dropped: a single row of tiles exceeds "
                         "the entry buffer (raise --fragment-budget)\n", (unsigned long long)stats.entry_overflow);
    } else if (stats.segments > 0) {
        say("  fragments: " + std::to_string(stats.fragments) + " stored (" + std::to_string(stats.pool_bytes >> 20) +
            " MiB pool, " + std::to_string(stats.bands) + " band(s)), " + std::to_string(stats.depth_culled) +
            " behind surfaces, longest list " + std::to_string(stats.max_list));
        if (stats.pixel_overflow)
            say("  per-pixel limit: " + std::to_string(stats.pixel_overflow) + " pixel(s) over " +
                std::to_string(settings.max_per_pixel) + " fragments, farthest merged");
        if (stats.pool_overflow)
            std::fprintf(stderr, "filiform-render: warning: %llu fragment(s) dropped: a single image row exceeds the "
                         "fragment pool (raise --fragment-budget)\n", (unsigned long long)stats.pool_overflow);
    }
    auto staged_image = [&]() -> Result<StagedFile> {
        if (cl.aovs) {
            FrameImage flat, hair, hairless;
            FF_TRY(deep, (*renderer)->render_deep(nullptr, &flat, &hair, &hairless));
            return stage_frame(still_output, flat, {{"hair", &hair}, {"hairless", &hairless}});
        }
        if (!cl.deep) return stage_frame(still_output, *image);
        FF_TRY(deep, (*renderer)->render_deep());
        say("  deep: " + std::to_string(deep.samples.size()) + " samples (" +
            std::to_string(deep.samples.size() * 24 >> 20) + " MiB of RGBA, Z, ZBack)");
        return stage_deep(still_output, deep);
    }();
    if (!staged_image) return error(staged_image.error());
    std::optional<StagedFile> staged_stats;
    if (!stats_path.empty()) {
        auto s = stage_text(stats_path, stats_json(stats));
        if (!s) return error(s.error());
        staged_stats.emplace(std::move(*s));
    }
    // Both are complete: only the renames are left, and a failed second one takes the first back.
    if (auto ok = staged_image->commit(); !ok) return error(ok.error());
    if (staged_stats) {
        if (auto ok = staged_stats->commit(); !ok) {
            std::error_code ec;
            std::filesystem::remove(still_output, ec);
            return error(ok.error());
        }
    }
    say("wrote " + still_output);
    return (*ctx)->validation_messages() > 0 ? 3 : 0;
}
