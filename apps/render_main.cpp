// filiform-render: renders a scene file (or the built-in default scene) headless to PNG or EXR.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>

#include <unistd.h>

#include "core/text.h"
#include "io/image_io.h"
#include "render/renderer.h"
#include "scene/scene_geometry.h"
#include "vk/context.h"

using namespace ff;

static const char* usage =
    "usage: filiform-render [SCENE.json] [options]\n"
    "  -o, --output FILE        output image, .png (8-bit sRGB, straight alpha) or .exr (float, premultiplied, Z)\n"
    "                           (default: filiform.png)\n"
    "  --width W --height H     override the scene camera's resolution\n"
    "  --surfaces MODE          rayquery | bvh | auto (default auto: ray queries when the device has them)\n"
    "  --shadow-res N           shadow-buffer resolution (default 2048)\n"
    "  --pcf K                  percentage-closer filter kernel, texels (default 3)\n"
    "  --method M               blend (the seed method, default; a k-buffer with a small --max-per-pixel),\n"
    "                           unsorted (blending in submission order), zbuffer (aliased opaque lines),\n"
    "                           wboit (weighted blended OIT), raytrace (the brute-force reference:\n"
    "                           everything ray traced, strands as cylinders, exact shadows)\n"
    "  --spp N                  reference samples per pixel, a square: 1, 4, 16, ... 1024 (default 16)\n"
    "  --surface-spp N          blend method: surface samples per pixel per axis (default 1)\n"
    "  --visibility V           lists (default: per-pixel linked lists sorted back to front, Eq. 13.5),\n"
    "                           mask (screen tiles resolved front to back with sub-pixel coverage masks,\n"
    "                           the A-buffer: more accurate, a quarter of the memory) or independent\n"
    "                           (the same tiles, Eq. 13.5)\n"
    "  --max-per-pixel K        lists: fragments sorted exactly per pixel; independent: fragments blended\n"
    "                           exactly front to back; farther ones are merged (default 32, at most 128;\n"
    "                           mask has no limit)\n"
    "  --fragment-budget MIB    tile entries' (lists: fragment pool's) memory budget (default 256, capped\n"
    "                           by the device)\n"
    "  --hair-shadows MODE      binary (the seed's composite buffer, default: hair is an opaque occluder),\n"
    "                           dom (deep opacity maps: fractional hair shadows) or none\n"
    "  --dom-layers N           deep opacity layers (default 4)\n"
    "  --dom-res N              deep opacity maps' resolution per light (default 1024; their window fits\n"
    "                           the hair, so their texels are finer than the --shadow-res map's)\n"
    "  --dom-spacing S          first layer's thickness, world units (default: one deep-opacity texel)\n"
    "  --dom-growth G           each layer G times the one before (default: the layers span the hair)\n"
    "  --dom-pcf K              deep opacity filter, texels per side (default 1: bilinear)\n"
    "  --shadow-cache on|off    keep shadow buffers between frames (default on; off remakes them every\n"
    "                           frame, as moving hair needs: what --frames timings then include)\n"
    "  --lod on|off             level of detail (default on): cull, thin and simplify strands per view\n"
    "  --lod-px E               level-of-detail error, pixels (default 0.25): strands thinner are thinned\n"
    "                           stochastically and widened; polylines simplified to within E / 2\n"
    "  --no-hair                render the hairless scene only\n"
    "  --frames N               render N frames; N > 1 reports per-pass medians of frames 2..N\n"
    "  --stats FILE             write per-pass milliseconds and counts as JSON\n"
    "  --validation             enable the Khronos validation layer (also FF_VALIDATION=1)\n"
    "  -q, --quiet              print errors only\n";

static bool parse_uint(const char* s, uint32_t& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    unsigned long v = std::strtoul(s, &end, 10);
    if (*end || v > 0xffffffffu || s[0] == '-') return false;
    out = uint32_t(v);
    return true;
}

static std::string json_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) o += c;
    }
    return o;
}

static std::string stats_json(const FrameStats& s) {
    std::ostringstream f;
    {
        f << "{\n  \"device\": \"" << json_escape(s.device) << "\",\n  \"surface_path\": \"" << s.surface_path
          << "\",\n  \"width\": " << s.width << ", \"height\": " << s.height << ",\n  \"passes_ms\": {";
        for (size_t i = 0; i < s.passes.size(); ++i)
            f << (i ? ", " : "") << "\"" << s.passes[i].first << "\": " << s.passes[i].second;
        f << "},\n  \"gpu_ms\": " << s.gpu_ms << ", \"wall_ms\": " << s.wall_ms << ",\n  \"triangles\": " << s.triangles
          << ", \"strands\": " << s.strands << ", \"segments\": " << s.segments << ",\n  \"fragments\": " << s.fragments
          << ", \"depth_culled\": " << s.depth_culled << ", \"pool_overflow\": " << s.pool_overflow
          << ", \"pixel_overflow\": " << s.pixel_overflow << ", \"max_list\": " << s.max_list << ",\n  \"bands\": "
          << s.bands << ", \"retries\": " << s.retries << ", \"pool_bytes\": " << s.pool_bytes
          << ",\n  \"visibility\": \"" << s.visibility << "\", \"visibility_bytes\": " << s.visibility_bytes
          << ", \"tiles\": " << s.tiles << ", \"tile_entries\": " << s.tile_entries << ", \"tile_batches\": "
          << s.tile_batches << ", \"pixels_done\": " << s.pixels_done << ", \"tiles_done\": " << s.tiles_done
          << ", \"hidden\": " << s.hidden << ", \"entry_overflow\": " << s.entry_overflow
          << ",\n  \"lod\": {\"strands\": "
          << s.lod_strands << ", \"culled\": " << s.lod_culled << ", \"thinned\": " << s.lod_thinned << ", \"segments\": "
          << s.lod_segments << ", \"simplified\": " << s.lod_simplified << "}\n}\n";
    }
    return f.str();
}

static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Per-pass medians over runs (counts are those of the last run; they do not change between frames).
static FrameStats median_stats(const std::vector<FrameStats>& runs) {
    FrameStats m = runs.back();
    for (size_t p = 0; p < m.passes.size(); ++p) {
        std::vector<double> v;
        for (auto& r : runs)
            if (p < r.passes.size()) v.push_back(r.passes[p].second);
        m.passes[p].second = median(v);
    }
    std::vector<double> gpu, wall;
    for (auto& r : runs) {
        gpu.push_back(r.gpu_ms);
        wall.push_back(r.wall_ms);
    }
    m.gpu_ms = median(gpu);
    m.wall_ms = median(wall);
    return m;
}

int main(int argc, char** argv) {
    std::string scene_path, output = "filiform.png", stats_path;
    RenderSettings settings;
    std::optional<uint32_t> width, height;
    uint32_t frames = 1;
    bool quiet = false, validation = false;
    auto bad = [&](const std::string& msg) {
        std::fprintf(stderr, "filiform-render: error: %s\n", msg.c_str());
        return 2;
    };
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        auto uint_opt = [&](uint32_t& dst) {
            const char* v = value();
            return parse_uint(v, dst);
        };
        // The next argument as a finite float in [lo, hi]; false (dst untouched) otherwise.
        auto float_opt = [&](float& dst, float lo, float hi) {
            const char* v = value();
            char* end = nullptr;
            float f = v ? std::strtof(v, &end) : 0.0f;
            if (!v || *end || !std::isfinite(f) || !(f >= lo) || !(f <= hi)) return false;
            dst = f;
            return true;
        };
        if (a == "-h" || a == "--help") {
            std::fputs(usage, stdout);
            return 0;
        } else if (a == "-o" || a == "--output") {
            const char* v = value();
            if (!v) return bad(a + ": expects a file name");
            output = v;
        } else if (a == "--width" || a == "--height") {
            uint32_t v;
            if (!uint_opt(v) || v == 0) return bad(a + ": expects a positive integer");
            (a == "--width" ? width : height) = v;
        } else if (a == "--surfaces") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "rayquery") settings.surfaces = SurfacePath::rayquery;
            else if (m == "bvh") settings.surfaces = SurfacePath::bvh;
            else if (m == "auto") settings.surfaces = SurfacePath::automatic;
            else return bad("--surfaces: expects rayquery, bvh or auto, got " + quote_value(m));
        } else if (a == "--shadow-res") {
            if (!uint_opt(settings.shadow_res)) return bad("--shadow-res: expects a positive integer");
        } else if (a == "--pcf") {
            if (!uint_opt(settings.pcf)) return bad("--pcf: expects a positive integer");
        } else if (a == "--spp") {
            if (!uint_opt(settings.raytrace_spp)) return bad("--spp: expects a positive integer");
        } else if (a == "--surface-spp") {
            if (!uint_opt(settings.surface_spp)) return bad("--surface-spp: expects a positive integer");
        } else if (a == "--method") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "blend") settings.method = Method::blend;
            else if (m == "unsorted") settings.method = Method::unsorted;
            else if (m == "zbuffer") settings.method = Method::zbuffer;
            else if (m == "wboit") settings.method = Method::wboit;
            else if (m == "raytrace") settings.method = Method::raytrace;
            else return bad("--method: expects blend, unsorted, zbuffer, wboit or raytrace, got " + quote_value(m));
        } else if (a == "--visibility") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "mask") settings.visibility = Visibility::mask;
            else if (m == "independent") settings.visibility = Visibility::independent;
            else if (m == "lists") settings.visibility = Visibility::lists;
            else return bad("--visibility: expects mask, independent or lists, got " + quote_value(m));
        } else if (a == "--max-per-pixel") {
            if (!uint_opt(settings.max_per_pixel)) return bad("--max-per-pixel: expects a positive integer");
        } else if (a == "--fragment-budget") {
            uint32_t mib;
            if (!uint_opt(mib) || mib == 0) return bad("--fragment-budget: expects MiB, a positive integer");
            settings.fragment_budget = uint64_t(mib) << 20;
        } else if (a == "--hair-shadows") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "dom") settings.hair_shadow_mode = HairShadowMode::dom;
            else if (m == "binary") settings.hair_shadow_mode = HairShadowMode::binary;
            else if (m != "none" && m != "off" && m != "on")
                return bad("--hair-shadows: expects dom, binary or none, got " + quote_value(m));
            settings.hair_shadows = m != "none" && m != "off";
        } else if (a == "--dom-layers") {
            if (!uint_opt(settings.dom_layers)) return bad("--dom-layers: expects a positive integer");
        } else if (a == "--dom-spacing") {
            if (!float_opt(settings.dom_spacing, 1e-30f, 1e30f))
                return bad("--dom-spacing: expects a positive number (world units)");
        } else if (a == "--dom-res") {
            if (!uint_opt(settings.dom_res)) return bad("--dom-res: expects a positive integer");
        } else if (a == "--dom-pcf") {
            if (!uint_opt(settings.dom_pcf)) return bad("--dom-pcf: expects a positive integer");
        } else if (a == "--dom-growth") {
            if (!float_opt(settings.dom_growth, 1.0f, 1e30f)) return bad("--dom-growth: expects a number >= 1");
        } else if (a == "--shadow-cache") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m != "on" && m != "off") return bad("--shadow-cache: expects on or off, got " + quote_value(m));
            settings.cache_shadows = m == "on";
        } else if (a == "--lod") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m != "on" && m != "off") return bad("--lod: expects on or off, got " + quote_value(m));
            settings.lod = m == "on";
        } else if (a == "--lod-px") {
            if (!float_opt(settings.lod_px, 1e-30f, 64.0f)) return bad("--lod-px: expects a number in (0, 64]");
        } else if (a == "--no-hair") {
            settings.hair = false;
        } else if (a == "--frames") {
            if (!uint_opt(frames) || frames == 0) return bad("--frames: expects a positive integer");
        } else if (a == "--stats") {
            const char* v = value();
            if (!v) return bad("--stats: expects a file name");
            stats_path = v;
        } else if (a == "--validation") {
            validation = true;
        } else if (a == "-q" || a == "--quiet") {
            quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            return bad("unknown option " + quote_value(a) + " (see --help)");
        } else if (scene_path.empty()) {
            scene_path = a;
        } else {
            return bad("more than one scene file given (" + quote_value(scene_path) + ", " + quote_value(a) + ")");
        }
    }
    auto say = [&](const std::string& s) {
        if (!quiet) std::fprintf(stderr, "%s\n", s.c_str());
    };
    auto error = [&](const Error& e) {
        std::fprintf(stderr, "filiform-render: error: %s\n", e.message.c_str());
        return 1;
    };

    // Every output is checked before any work, so that a bad --stats path does not cost a render, and is
    // written under a temporary name and moved into place with the others at the end: all outputs or none.
    if (auto ok = check_frame_path(output); !ok) return error({"--output: " + ok.error().message});
    if (!stats_path.empty()) {
        if (auto ok = check_output_path(stats_path); !ok) return error({"--stats: " + ok.error().message});
        std::error_code ec1, ec2;
        if (std::filesystem::weakly_canonical(stats_path, ec1) == std::filesystem::weakly_canonical(output, ec2))
            return error({"--stats: " + stats_path + " is also the --output image"});
    }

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

    // The device first, so that an image it cannot hold is refused before the geometry is loaded; the error
    // names the size as the user gave it.
    vk::ContextOptions opts;
    opts.validation = validation;
    auto ctx = vk::Context::create(opts);
    if (!ctx) return error(ctx.error());
    {
        const std::string in_scene = (scene_path.empty() ? std::string("built-in scene") : scene_path) + ": camera.";
        auto ok = check_image_size(**ctx, scene.camera.width, scene.camera.height,
                                   width ? std::string("--width") : in_scene + "width",
                                   height ? std::string("--height") : in_scene + "height");
        if (!ok) return error(ok.error());
    }

    auto geometry = load_geometry(scene, [&](const std::string& s) { say("  " + s); });
    if (!geometry) return error(geometry.error());
    auto renderer = Renderer::create(**ctx, scene, *geometry, settings);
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
        if (i > 0 || frames == 1) runs.push_back(stats);
    }
    if (frames > 1 && isatty(2) && !quiet) std::fprintf(stderr, "\n");
    stats = median_stats(runs);
    if ((*ctx)->validation_messages() > 0)
        std::fprintf(stderr, "filiform-render: %u validation message(s)\n", (*ctx)->validation_messages());

    for (auto& [name, ms] : stats.passes) say("  " + name + ": " + std::to_string(ms) + " ms");
    say("  gpu total: " + std::to_string(stats.gpu_ms) + " ms, wall " + std::to_string(stats.wall_ms) + " ms");
    if (stats.segments > 0 && settings.lod && settings.hair && settings.method != Method::raytrace)
        say("  lod: camera " + std::to_string(stats.lod_strands) + " strands / " + std::to_string(stats.lod_segments) +
            " segments drawn, " + std::to_string(stats.lod_culled) + " culled, " + std::to_string(stats.lod_thinned) +
            " thinned, " + std::to_string(stats.lod_simplified) + " segments simplified away; lights: " +
            (settings.hair_shadows && settings.hair_shadow_mode == HairShadowMode::dom
                 ? std::string("every strand, thinned in the deep-opacity walk")
                 : std::string("full detail (the binary buffer is not coverage-based)")));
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
    auto staged_image = stage_frame(output, *image);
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
            std::filesystem::remove(output, ec);
            return error(ok.error());
        }
    }
    say("wrote " + output);
    return (*ctx)->validation_messages() > 0 ? 3 : 0;
}
