#include "command_line.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/text.h"

namespace ff {

namespace {

// An option of the apps' own, and the apps that take it.
struct AppOption {
    Option<CommandLine> option;
    bool render, view;
    bool before_settings;  // listed before the settings' options in --help (else after)
};

std::optional<std::string> file_name(const char* v, std::string& dst) {
    if (!v || !*v) return std::string("a file name");
    dst = v;
    return std::nullopt;
}

// A switch (an option without a value) that sets one field.
template <bool CommandLine::*Field, bool Value = true>
std::optional<std::string> set_switch(const char*, CommandLine& c) {
    c.*Field = Value;
    return std::nullopt;
}

std::optional<std::string> positive(const char* v, uint32_t& dst) {
    uint32_t x;
    if (!parse_uint(v, x) || x == 0) return std::string("a positive integer");
    dst = x;
    return std::nullopt;
}

std::optional<std::string> positive_override(const char* v, std::optional<uint32_t>& dst) {
    uint32_t x;
    if (auto e = positive(v, x)) return e;
    dst = x;
    return std::nullopt;
}

const std::vector<AppOption>& app_options() {
    using R = std::optional<std::string>;
    static const std::vector<AppOption> table = {
        {{"-o, --output", "FILE",
          "output image, .png (8-bit sRGB, straight alpha) or .exr (float, premultiplied, Z)\n(default: filiform.png)",
          [](const char* v, CommandLine& c) { return file_name(v, c.output); }},
         true, false, true},
        {{"--width", "W", "override the scene camera's width, pixels",
          [](const char* v, CommandLine& c) { return positive_override(v, c.width); }},
         true, false, true},
        {{"--height", "H", "override the scene camera's height, pixels",
          [](const char* v, CommandLine& c) { return positive_override(v, c.height); }},
         true, false, true},
        {{"--frames", "N", "render N frames; N > 1 reports per-pass medians of frames 2..N",
          [](const char* v, CommandLine& c) { return positive(v, c.frames); }},
         true, false, false},
        {{"--frame-range", "A-B[:STEP]",
          "render animation frames A to B (every STEP-th; \"scene\": the scene's own keys' or turntable's\n"
          "range); -o then holds a frame pattern (out.%04d.exr);\n"
          "a failed frame leaves no file and the others are still rendered (exit status 1)",
          [](const char* v, CommandLine& c) -> R {
              FrameRange r;
              if (auto e = parse_frame_range(v, r)) return e;
              c.frame_range = r;
              return std::nullopt;
          }},
         true, false, false},
        {{"--skip-existing", "", "with --frame-range: skip frames whose output file exists (outputs are written\n"
          "whole or not at all, so a re-queued job resumes)",
          set_switch<&CommandLine::skip_existing>},
         true, false, false},
        {{"--slurm-array", "", "with --frame-range: render this Slurm array task's contiguous chunk of the range\n"
          "(from SLURM_ARRAY_TASK_ID, _MIN, _MAX or _COUNT; README \"Render farms\")",
          set_switch<&CommandLine::slurm_array>},
         true, false, false},
        {{"--deep", "", "write -o (.exr) as an OpenEXR deep image: per pixel the strand fragments front to back,\n"
          "the hairless surface and the background (Z, ZBack, premultiplied RGBA), for deep compositing;\n"
          "it renders with the per-pixel lists (--visibility lists unless another is given)",
          set_switch<&CommandLine::deep>},
         true, false, false},
        {{"--aovs", "", "add layers to the flat -o .exr: hair.R,G,B,A (the strands alone, premultiplied, over\n"
          "nothing) and hairless.R,G,B,A (the hairless surface over the background); it renders with the\n"
          "per-pixel lists (--visibility lists unless another is given)",
          set_switch<&CommandLine::aovs>},
         true, false, false},
        {{"--stats", "FILE", "write per-pass milliseconds and counts as JSON",
          [](const char* v, CommandLine& c) { return file_name(v, c.stats_path); }},
         true, false, false},
        {{"--no-refine", "", "after the full-quality frame, do not render a refining one (surfaces supersampled)",
          set_switch<&CommandLine::refine, false>},
         false, true, false},
        {{"--validation", "", "enable the Khronos validation layer (also FF_VALIDATION=1)",
          set_switch<&CommandLine::validation>},
         true, true, false},
        {{"-q, --quiet", "", "print errors only",
          set_switch<&CommandLine::quiet>},
         true, true, false},
    };
    return table;
}

// The viewer's scripted mode, listed under its own heading.
const std::vector<Option<CommandLine>>& script_options() {
    using R = std::optional<std::string>;
    static const std::vector<Option<CommandLine>> table = {
        {"--frames", "N", "N scripted input steps (at 60 per second; orbit steps with --orbit)",
         [](const char* v, CommandLine& c) { return positive(v, c.frames); }},
        {"--screenshot", "FILE", "write the last full-quality frame (.png or .exr)",
         [](const char* v, CommandLine& c) { return file_name(v, c.screenshot); }},
        {"--orbit", "DEG", "orbit DEG degrees in total over the steps",
         [](const char* v, CommandLine& c) -> R {
             if (!parse_float(v, c.orbit_deg)) return std::string("degrees");
             return std::nullopt;
         }},
        {"--interrupt", "", "one more orbit step while the full frame after the orbit renders (it is cancelled)",
         set_switch<&CommandLine::interrupt>},
        {"--hold", "SECONDS", "then keep running until the scene file has rested that long (reload tests)",
         [](const char* v, CommandLine& c) -> R {
             float s = 0.0f;
             if (!parse_float(v, s) || !(s >= 0.0f) || s > 3600.0f) return std::string("seconds in 0..3600");
             c.hold_s = s;
             return std::nullopt;
         }},
        {"--stats", "FILE", "write the run's measurements as JSON: preview_fps, input_latency_ms, ui_hz, frames",
         [](const char* v, CommandLine& c) { return file_name(v, c.stats_path); }},
        {"--resize", "WxH", "resize the window to WxH at step N/2",
         [](const char* v, CommandLine& c) -> R {
             unsigned w = 0, h = 0;
             char tail = 0;
             if (!v || std::sscanf(v, "%ux%u%c", &w, &h, &tail) != 2 || w == 0 || h == 0 || w > 16384 || h > 16384)
                 return std::string("WxH, e.g. 320x240");
             c.resize_w = w;
             c.resize_h = h;
             return std::nullopt;
         }},
    };
    return table;
}

bool matches(std::string_view flags, std::string_view arg) {
    for (size_t i = 0; i <= flags.size();) {
        size_t comma = flags.find(", ", i);
        std::string_view f = flags.substr(i, comma == std::string_view::npos ? std::string_view::npos : comma - i);
        if (f == arg) return true;
        if (comma == std::string_view::npos) break;
        i = comma + 2;
    }
    return false;
}

}  // namespace

std::string usage(App app) {
    std::string out;
    const bool render = app == App::render;
    out += render ? "usage: filiform-render [SCENE.json] [options]\n"
                  : "usage: filiform-view [SCENE.json] [options]\n"
                    "  Shows a scene (the built-in default scene without a file) in a window; the scene file is\n"
                    "  reloaded when it changes on disk.\n"
                    "options:\n";
    auto own = [&](bool before) {
        for (const AppOption& o : app_options())
            if ((render ? o.render : o.view) && o.before_settings == before)
                out += option_usage(o.option.flags, o.option.metavar, o.option.help);
    };
    own(true);
    for (const SettingOption& o : setting_options()) out += option_usage(o.flags, o.metavar, o.help);
    own(false);
    if (!render) {
        out += "scripted mode (tests, measurements): input steps from the scene's camera, then waits for the view's\n"
               "final frame, writes the screenshot and exits\n";
        for (const auto& o : script_options()) out += option_usage(o.flags, o.metavar, o.help);
        out += "  exit status: 0, 1 on an error, 3 if the validation layer reported anything\n";
    }
    return out;
}

Result<CommandLine> parse_command_line(App app, std::span<const char* const> args) {
    CommandLine c;
    c.frames = app == App::render ? 1 : 0;
    const bool render = app == App::render;
    bool visibility_given = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string a = args[i];
        // The option's value: the next argument, or null for a switch (and at the end of the list).
        auto apply = [&](std::string_view flag, std::string_view metavar, auto&& set) -> Result<void> {
            const char* v = nullptr;
            if (!metavar.empty() && i + 1 < args.size()) v = args[++i];
            if (auto expects = set(v)) {
                std::string msg = std::string(flag) + ": expects " + *expects;
                if (v) msg += ", got " + quote_value(v);
                return fail(msg);
            }
            return {};
        };
        if (a == "-h" || a == "--help" || (!render && a == "-?")) {
            c.help = true;
            return c;
        }
        bool found = false;
        for (const SettingOption& o : setting_options()) {
            if (!matches(o.flags, a)) continue;
            if (o.flags == "--visibility") visibility_given = true;
            if (auto ok = apply(a, o.metavar, [&](const char* v) { return o.set(v, c.settings); }); !ok)
                return std::unexpected(ok.error());
            found = true;
            break;
        }
        for (const AppOption& o : app_options()) {
            if (found || !(render ? o.render : o.view) || !matches(o.option.flags, a)) continue;
            if (auto ok = apply(a, o.option.metavar, [&](const char* v) { return o.option.set(v, c); }); !ok)
                return std::unexpected(ok.error());
            found = true;
        }
        for (const auto& o : script_options()) {
            if (found || render || !matches(o.flags, a)) continue;
            if (auto ok = apply(a, o.metavar, [&](const char* v) { return o.set(v, c); }); !ok)
                return std::unexpected(ok.error());
            found = true;
        }
        if (found) continue;
        if (!a.empty() && a[0] == '-') return fail("unknown option " + quote_value(a) + " (see --help)");
        if (!c.scene_path.empty())
            return fail("more than one scene file given (" + quote_value(c.scene_path) + ", " + quote_value(a) + ")");
        c.scene_path = a;
    }
    if (render) {
        if ((c.skip_existing || c.slurm_array) && !c.frame_range)
            return fail(std::string(c.skip_existing ? "--skip-existing" : "--slurm-array") +
                        ": needs --frame-range A-B");
        std::string ext = std::filesystem::path(c.output).extension().string();
        for (char& ch : ext) ch = char(std::tolower((unsigned char)ch));
        if (c.deep && ext != ".exr") return fail("--deep: writes an OpenEXR deep image: -o must end in .exr");
        // Deep samples (and the layers --aovs takes from them) are the per-pixel lists' fragments; the tiles keep none.
        if ((c.deep || c.aovs) && !visibility_given) c.settings.visibility = Visibility::lists;
        if (c.aovs && (ext != ".exr" || c.deep))
            return fail("--aovs: adds layers to a flat OpenEXR image: -o must end in .exr, without --deep");
        if (c.frame_range && (c.frame_range->from_scene || c.frame_range->frames().size() > 1) && !c.stats_path.empty())
            return fail("--stats: describes one frame; a --frame-range of several prints each frame's time");
    }
    if (!render) {
        if (!c.screenshot.empty() && c.frames == 0) c.frames = 1;
        if ((c.orbit_deg != 0.0f || c.resize_w || c.interrupt || c.hold_s > 0.0 || !c.stats_path.empty()) &&
            c.frames == 0)
            return fail("--orbit, --resize, --interrupt, --hold and --stats are for scripted runs (with --frames N)");
    }
    return c;
}

}  // namespace ff
