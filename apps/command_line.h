// The command lines of filiform-render and filiform-view, parsed from one table: the render settings' options
// (render/options.h) and the apps' own (output, frames, the viewer's scripted mode, ...). The usage text is
// printed from the same table. Kept apart from main() so that the parser can be tested and fuzzed on its own
// (tests/fuzz/fuzz_options.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "core/result.h"
#include "render/options.h"
#include "render/settings.h"
#include "sequence.h"

namespace ff {

enum class App { render, view };

struct CommandLine {
    std::string scene_path;  // empty: the built-in default scene
    RenderSettings settings;
    bool quiet = false, validation = false;
    bool help = false;  // -h/--help: print usage() and exit 0; the options after it are not read
    // filiform-render: --frames N renders N frames (1 by default). filiform-view: N > 0 is the scripted mode
    // (0 by default: interactive).
    uint32_t frames = 0;
    // filiform-render
    std::string output = "filiform.png";
    std::string stats_path;                 // empty: no stats file
    std::optional<uint32_t> width, height;  // override the scene camera's resolution
    std::optional<FrameRange> frame_range;  // animation frames to render (output with a frame pattern)
    bool skip_existing = false;             // frames whose output exists are not rendered again
    bool slurm_array = false;               // this Slurm array task renders its chunk of the range
    bool deep = false;                      // -o is an OpenEXR deep image (io/deep_image.h)
    bool aovs = false;                      // the flat .exr gets "hair" and "hairless" layers
    // filiform-view
    bool refine = true;  // a refining frame (supersampled surfaces) after the full one
    // filiform-view's scripted mode (stats_path too: latency and rates as JSON)
    std::string screenshot;
    float orbit_deg = 0.0f;
    uint32_t resize_w = 0, resize_h = 0;
    bool interrupt = false;  // one more input while the full frame after the orbit renders
    double hold_s = 0.0;     // then run until the scene file has not changed for this long
};

// --help's text for one app: its synopsis, then every option it takes, from the table.
std::string usage(App app);

// Parses the arguments after the program name. An error is one line that names the option and quotes (escaped,
// shortened) any value it echoes: "--pcf: expects an integer in 1..15, got \"40\"", "unknown option \"--x\" (see
// --help)". Values are checked for their form and range here; limits that need the device are checked by
// validate() when the renderer is made.
Result<CommandLine> parse_command_line(App app, std::span<const char* const> args);

}  // namespace ff
