#include "render/options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "core/text.h"
#include "ff_shared.h"

namespace ff {

bool parse_uint(const char* s, uint32_t& out) {
    if (!s || *s < '0' || *s > '9') return false;
    char* end = nullptr;
    unsigned long long v = std::strtoull(s, &end, 10);
    if (*end || v > 0xffffffffull) return false;
    out = uint32_t(v);
    return true;
}

bool parse_float(const char* s, float& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    float f = std::strtof(s, &end);
    if (*end || !std::isfinite(f)) return false;
    out = f;
    return true;
}

std::string option_usage(std::string_view flags, std::string_view metavar, std::string_view help) {
    std::string head = "  ";
    head.append(flags);
    if (!metavar.empty()) head.append(" ").append(metavar);
    std::string out = head;
    const std::string indent(27, ' ');
    if (head.size() + 1 > indent.size()) out += "\n" + indent;
    else out += std::string(indent.size() - head.size(), ' ');
    for (size_t i = 0; i < help.size();) {
        size_t nl = help.find('\n', i);
        std::string_view line = help.substr(i, nl == std::string_view::npos ? std::string_view::npos : nl - i);
        out += (i ? indent : "") + std::string(line) + "\n";
        if (nl == std::string_view::npos) break;
        i = nl + 1;
    }
    return out;
}

namespace {

using Set = std::function<std::optional<std::string>(const char*, RenderSettings&)>;
using Check = std::function<std::optional<std::string>(const RenderSettings&)>;
using std::nullopt;

std::string range_text(uint32_t lo, uint32_t hi) { return std::to_string(lo) + ".." + std::to_string(hi); }

// An integer field within [lo, hi]; `extra` adds a condition (the reference's square sample counts).
SettingOption uint_option(std::string_view flag, std::string_view metavar, uint32_t RenderSettings::*field, uint32_t lo,
                          uint32_t hi, std::string_view help, bool (*extra)(uint32_t) = nullptr,
                          std::string_view extra_text = {}) {
    const std::string expects = "an integer in " + range_text(lo, hi) + std::string(extra_text);
    Set set = [=](const char* v, RenderSettings& s) -> std::optional<std::string> {
        uint32_t x;
        if (!parse_uint(v, x) || x < lo || x > hi || (extra && !extra(x))) return expects;
        s.*field = x;
        return nullopt;
    };
    Check check = [=](const RenderSettings& s) -> std::optional<std::string> {
        uint32_t x = s.*field;
        if (x < lo || x > hi || (extra && !extra(x)))
            return std::to_string(x) + " is not " + expects;
        return nullopt;
    };
    return {flag, metavar, help, set, check};
}

// A float field within [lo, hi] (or (lo, hi] with open_lo), or exactly `automatic` (the "choose for me" value
// a flag cannot give).
SettingOption float_option(std::string_view flag, std::string_view metavar, float RenderSettings::*field, float lo,
                           bool open_lo, float hi, std::string_view expects_text, std::optional<float> automatic,
                           std::string_view help) {
    const std::string expects(expects_text);
    auto ok = [=](float x) { return std::isfinite(x) && (open_lo ? x > lo : x >= lo) && x <= hi; };
    Set set = [=](const char* v, RenderSettings& s) -> std::optional<std::string> {
        float x;
        if (!parse_float(v, x) || !ok(x)) return expects;
        s.*field = x;
        return nullopt;
    };
    Check check = [=](const RenderSettings& s) -> std::optional<std::string> {
        float x = s.*field;
        if (ok(x) || (automatic && x == *automatic)) return nullopt;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", double(x));
        return std::string(buf) + " is not " + expects;
    };
    return {flag, metavar, help, set, check};
}

// One of a few names for an enum field.
template <class E>
SettingOption choice_option(std::string_view flag, std::string_view metavar, E RenderSettings::*field,
                            std::vector<std::pair<std::string_view, E>> names, std::string_view help) {
    std::string expects;
    for (size_t i = 0; i < names.size(); ++i)
        expects += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + std::string(names[i].first);
    Set set = [=](const char* v, RenderSettings& s) -> std::optional<std::string> {
        for (auto& [name, value] : names)
            if (v && name == v) {
                s.*field = value;
                return nullopt;
            }
        return expects;
    };
    return {flag, metavar, help, set};
}

SettingOption on_off_option(std::string_view flag, bool RenderSettings::*field, std::string_view help) {
    Set set = [=](const char* v, RenderSettings& s) -> std::optional<std::string> {
        std::string_view m = v ? v : "";
        if (m != "on" && m != "off") return std::string("on or off");
        s.*field = m == "on";
        return nullopt;
    };
    return {flag, "on|off", help, set};
}

bool is_square(uint32_t n) {
    uint32_t r = uint32_t(std::lround(std::sqrt(double(n))));
    return r * r == n;
}

std::vector<SettingOption> make_table() {
    std::vector<SettingOption> t;
    t.push_back(choice_option("--surfaces", "MODE", &RenderSettings::surfaces,
                              {{"rayquery", SurfacePath::rayquery}, {"bvh", SurfacePath::bvh}, {"auto", SurfacePath::automatic}},
                              "rayquery | bvh | auto (default auto: ray queries on a GPU that has them, else the BVH;\n"
                              "on a CPU device such as lavapipe the BVH is faster)"));
    t.push_back(uint_option("--shadow-res", "N", &RenderSettings::shadow_res, 16, 16384,
                            "shadow-buffer resolution (default 2048; at most the device's largest image)"));
    t.push_back(uint_option("--pcf", "K", &RenderSettings::pcf, 1, 15,
                            "percentage-closer filter kernel, texels (default 3)"));
    t.push_back(choice_option("--method", "M", &RenderSettings::method,
                              {{"blend", Method::blend}, {"unsorted", Method::unsorted}, {"zbuffer", Method::zbuffer},
                               {"wboit", Method::wboit}, {"raytrace", Method::raytrace}},
                              "blend (the seed method, default; a k-buffer with a small --max-per-pixel),\n"
                              "unsorted (blending in submission order), zbuffer (aliased opaque lines),\n"
                              "wboit (weighted blended OIT), raytrace (the brute-force reference:\n"
                              "everything ray traced, strands as cylinders, exact shadows)"));
    t.push_back(uint_option("--spp", "N", &RenderSettings::raytrace_spp, 1, 1024,
                            "reference samples per pixel, a square: 1, 4, 16, ... 1024 (default 16)", is_square,
                            ", a square (1, 4, 9, 16, ...)"));
    t.push_back(uint_option("--surface-spp", "N", &RenderSettings::surface_spp, 1, 32,
                            "blend method: surface samples per pixel per axis, at the pixels --surface-aa\n"
                            "chooses (default 3)"));
    t.push_back(choice_option("--surface-aa", "WHERE", &RenderSettings::surface_aa,
                              {{"edges", SurfaceAa::edges}, {"all", SurfaceAa::all}},
                              "pixels that get the --surface-spp samples: edges (default: those whose one\n"
                              "sample differs from a neighbour's in coverage, colour or depth) or all"));
    t.push_back(choice_option("--visibility", "V", &RenderSettings::visibility,
                              {{"mask", Visibility::mask}, {"independent", Visibility::independent}, {"lists", Visibility::lists}},
                              "mask (default: screen tiles resolved front to back with sub-pixel coverage\n"
                              "masks, the A-buffer), independent (the same tiles, Eq. 13.5) or lists\n"
                              "(the first pipeline: per-pixel linked lists sorted back to front, Eq. 13.5)"));
    t.push_back(uint_option("--max-per-pixel", "K", &RenderSettings::max_per_pixel, 1, 128,
                            "lists: fragments sorted exactly per pixel; independent: fragments blended\n"
                            "exactly front to back; farther ones are merged (default 32, at most 128;\n"
                            "mask has no limit)"));
    {
        // MiB on the command line, bytes in the settings.
        Set set = [](const char* v, RenderSettings& s) -> std::optional<std::string> {
            uint32_t mib;
            if (!parse_uint(v, mib) || mib == 0) return std::string("MiB, a positive integer");
            s.fragment_budget = uint64_t(mib) << 20;
            return nullopt;
        };
        Check check = [](const RenderSettings& s) -> std::optional<std::string> {
            // The tile entries' minimum (4096 entries of 8 bytes); the lists need 1024 nodes of 16.
            if (s.fragment_budget < (32u << 10))
                return std::to_string(s.fragment_budget) + " bytes, at least 32 KiB is needed";
            return nullopt;
        };
        t.push_back({"--fragment-budget", "MIB",
                     "tile entries' (lists: fragment pool's) memory budget (default 256, capped\nby the device)", set,
                     check});
    }
    {
        Set set = [](const char* v, RenderSettings& s) -> std::optional<std::string> {
            if (!v || !set_hair_shadows(v, s)) return std::string("binary, dom or none");
            return nullopt;
        };
        t.push_back({"--hair-shadows", "MODE",
                     "dom (default: deep opacity maps, fractional hair shadows), binary (the\n"
                     "seed's composite buffer: hair is an opaque occluder) or none",
                     set});
    }
    t.push_back(uint_option("--dom-layers", "N", &RenderSettings::dom_layers, 1, FF_DOM_MAX_LAYERS,
                            "deep opacity layers (default 6)"));
    {
        SettingOption o = uint_option("--dom-res", "N", &RenderSettings::dom_res, 16, 16384,
                                      "deep opacity maps' resolution per light (default 1024, halved while\n"
                                      "the lights' maps exceed one storage buffer; their window fits the\n"
                                      "hair, so their texels are finer than the --shadow-res map's)");
        o.set = [set = o.set](const char* v, RenderSettings& s) {
            auto e = set(v, s);
            if (!e) s.dom_res_auto = false;
            return e;
        };
        t.push_back(std::move(o));
    }
    t.push_back(float_option("--dom-spacing", "S", &RenderSettings::dom_spacing, 0.0f, true, 1e30f,
                             "a positive number (world units)", 0.0f,
                             "first layer's thickness, world units (default: one deep-opacity texel)"));
    t.push_back(float_option("--dom-growth", "G", &RenderSettings::dom_growth, 1.0f, false, 1e30f, "a number >= 1",
                             0.0f, "each layer G times the one before (default: the layers span the hair)"));
    t.push_back(uint_option("--dom-pcf", "K", &RenderSettings::dom_pcf, 1, 15,
                            "deep opacity filter, texels per side (default 1: bilinear)"));
    t.push_back(on_off_option("--shadow-cache", &RenderSettings::cache_shadows,
                              "keep shadow buffers between frames (default on; off remakes them every\n"
                              "frame, as moving hair needs: what --frames timings then include)"));
    t.push_back(on_off_option("--lod", &RenderSettings::lod,
                              "level of detail (default on): cull, thin and simplify strands per view"));
    t.push_back(float_option("--lod-px", "E", &RenderSettings::lod_px, 0.0f, true, 64.0f, "a number in (0, 64]",
                             std::nullopt,
                             "level-of-detail error, pixels (default 0.1): strands thinner are thinned\n"
                             "stochastically and widened; polylines simplified to within E / 2"));
    t.push_back({"--no-hair", "", "render the hairless scene only", [](const char*, RenderSettings& s) {
                     s.hair = false;
                     return std::optional<std::string>();
                 }});
    return t;
}

}  // namespace

bool set_hair_shadows(std::string_view m, RenderSettings& settings) {
    if (m != "dom" && m != "binary" && m != "none" && m != "on" && m != "off") return false;
    if (m == "dom") settings.hair_shadow_mode = HairShadowMode::dom;
    if (m == "binary") settings.hair_shadow_mode = HairShadowMode::binary;
    settings.hair_shadows = m != "none" && m != "off";
    return true;
}

std::span<const SettingOption> setting_options() {
    static const std::vector<SettingOption> table = make_table();
    return table;
}

Result<void> check_setting_ranges(const RenderSettings& settings) {
    for (const SettingOption& o : setting_options())
        if (o.check)
            if (auto wrong = o.check(settings)) return fail(std::string(o.name()) + ": " + *wrong);
    return {};
}

}  // namespace ff
