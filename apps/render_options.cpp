#include "render_options.h"

#include <cmath>
#include <cstdlib>

#include "core/text.h"

namespace ff {

const char* const render_usage =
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

namespace {

bool parse_uint(const char* s, uint32_t& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    unsigned long v = std::strtoul(s, &end, 10);
    if (*end || v > 0xffffffffu || s[0] == '-') return false;
    out = uint32_t(v);
    return true;
}

}  // namespace

bool set_hair_shadows(std::string_view m, RenderSettings& settings) {
    if (m != "dom" && m != "binary" && m != "none" && m != "on" && m != "off") return false;
    if (m == "dom") settings.hair_shadow_mode = HairShadowMode::dom;
    if (m == "binary") settings.hair_shadow_mode = HairShadowMode::binary;
    settings.hair_shadows = m != "none" && m != "off";
    return true;
}

Result<RenderOptions> parse_render_options(std::span<const char* const> args) {
    RenderOptions o;
    for (size_t i = 0; i < args.size(); ++i) {
        std::string a = args[i];
        auto value = [&]() -> const char* { return i + 1 < args.size() ? args[++i] : nullptr; };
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
            o.help = true;
            return o;
        } else if (a == "-o" || a == "--output") {
            const char* v = value();
            if (!v || !*v) return fail(a + ": expects a file name");
            o.output = v;
        } else if (a == "--width" || a == "--height") {
            uint32_t v;
            if (!uint_opt(v) || v == 0) return fail(a + ": expects a positive integer");
            (a == "--width" ? o.width : o.height) = v;
        } else if (a == "--surfaces") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "rayquery") o.settings.surfaces = SurfacePath::rayquery;
            else if (m == "bvh") o.settings.surfaces = SurfacePath::bvh;
            else if (m == "auto") o.settings.surfaces = SurfacePath::automatic;
            else return fail("--surfaces: expects rayquery, bvh or auto, got " + quote_value(m));
        } else if (a == "--shadow-res") {
            if (!uint_opt(o.settings.shadow_res)) return fail("--shadow-res: expects a positive integer");
        } else if (a == "--pcf") {
            if (!uint_opt(o.settings.pcf)) return fail("--pcf: expects a positive integer");
        } else if (a == "--spp") {
            if (!uint_opt(o.settings.raytrace_spp)) return fail("--spp: expects a positive integer");
        } else if (a == "--surface-spp") {
            if (!uint_opt(o.settings.surface_spp)) return fail("--surface-spp: expects a positive integer");
        } else if (a == "--method") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "blend") o.settings.method = Method::blend;
            else if (m == "unsorted") o.settings.method = Method::unsorted;
            else if (m == "zbuffer") o.settings.method = Method::zbuffer;
            else if (m == "wboit") o.settings.method = Method::wboit;
            else if (m == "raytrace") o.settings.method = Method::raytrace;
            else return fail("--method: expects blend, unsorted, zbuffer, wboit or raytrace, got " + quote_value(m));
        } else if (a == "--visibility") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m == "mask") o.settings.visibility = Visibility::mask;
            else if (m == "independent") o.settings.visibility = Visibility::independent;
            else if (m == "lists") o.settings.visibility = Visibility::lists;
            else return fail("--visibility: expects mask, independent or lists, got " + quote_value(m));
        } else if (a == "--max-per-pixel") {
            if (!uint_opt(o.settings.max_per_pixel)) return fail("--max-per-pixel: expects a positive integer");
        } else if (a == "--fragment-budget") {
            uint32_t mib;
            if (!uint_opt(mib) || mib == 0) return fail("--fragment-budget: expects MiB, a positive integer");
            o.settings.fragment_budget = uint64_t(mib) << 20;
        } else if (a == "--hair-shadows") {
            const char* v = value();
            std::string m = v ? v : "";
            if (!set_hair_shadows(m, o.settings))
                return fail("--hair-shadows: expects dom, binary or none, got " + quote_value(m));
        } else if (a == "--dom-layers") {
            if (!uint_opt(o.settings.dom_layers)) return fail("--dom-layers: expects a positive integer");
        } else if (a == "--dom-spacing") {
            if (!float_opt(o.settings.dom_spacing, 1e-30f, 1e30f))
                return fail("--dom-spacing: expects a positive number (world units)");
        } else if (a == "--dom-res") {
            if (!uint_opt(o.settings.dom_res)) return fail("--dom-res: expects a positive integer");
        } else if (a == "--dom-pcf") {
            if (!uint_opt(o.settings.dom_pcf)) return fail("--dom-pcf: expects a positive integer");
        } else if (a == "--dom-growth") {
            if (!float_opt(o.settings.dom_growth, 1.0f, 1e30f)) return fail("--dom-growth: expects a number >= 1");
        } else if (a == "--shadow-cache") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m != "on" && m != "off") return fail("--shadow-cache: expects on or off, got " + quote_value(m));
            o.settings.cache_shadows = m == "on";
        } else if (a == "--lod") {
            const char* v = value();
            std::string m = v ? v : "";
            if (m != "on" && m != "off") return fail("--lod: expects on or off, got " + quote_value(m));
            o.settings.lod = m == "on";
        } else if (a == "--lod-px") {
            if (!float_opt(o.settings.lod_px, 1e-30f, 64.0f)) return fail("--lod-px: expects a number in (0, 64]");
        } else if (a == "--no-hair") {
            o.settings.hair = false;
        } else if (a == "--frames") {
            if (!uint_opt(o.frames) || o.frames == 0) return fail("--o.frames: expects a positive integer");
        } else if (a == "--stats") {
            const char* v = value();
            if (!v || !*v) return fail("--stats: expects a file name");
            o.stats_path = v;
        } else if (a == "--validation") {
            o.validation = true;
        } else if (a == "-q" || a == "--quiet") {
            o.quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            return fail("unknown option " + quote_value(a) + " (see --help)");
        } else if (o.scene_path.empty()) {
            o.scene_path = a;
        } else {
            return fail("more than one scene file given (" + quote_value(o.scene_path) + ", " + quote_value(a) + ")");
        }
    }
    return o;
}

}  // namespace ff
