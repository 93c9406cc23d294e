// filiform-render's command line: the options, parsed into a RenderOptions, and the usage text.
// Kept apart from main() so that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_options.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/result.h"
#include "render/settings.h"

namespace ff {

struct RenderOptions {
    std::string scene_path;  // empty: the built-in default scene
    std::string output = "filiform.png";
    std::string stats_path;  // empty: no stats file
    RenderSettings settings;
    std::optional<uint32_t> width, height;  // override the scene camera's resolution
    uint32_t frames = 1;
    bool quiet = false, validation = false;
    bool help = false;  // -h/--help: print render_usage and exit 0; the options after it are not read
};

extern const char* const render_usage;

// Applies a --hair-shadows value, as both apps spell it: binary, dom or none (on and off are kept as older
// spellings of binary and none). False, with `settings` untouched, for anything else.
bool set_hair_shadows(std::string_view mode, RenderSettings& settings);

// Parses the arguments after the program name. An error is one line that names the option and quotes (escaped,
// shortened) any value it echoes: "--pcf: expects a positive integer", "unknown option \"--x\" (see --help)".
// Values are checked for their form and range here; limits that need the device are checked by the renderer.
Result<RenderOptions> parse_render_options(std::span<const char* const> args);

}  // namespace ff
