// The apps' option parser: parse_command_line, for both apps, on an argument list cut from arbitrary bytes (NUL
// separates arguments, as in argv). An error must be one clean line; accepted options must be in range
// (what the parser promises the renderer).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "command_line.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> args(1);
    for (size_t i = 0; i < size && args.size() <= 64; ++i) {
        if (data[i] == 0) args.emplace_back();
        else args.back() += char(data[i]);
    }
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    // The first byte picks the app, so that one corpus covers both.
    const ff::App app = size > 0 && (data[0] & 1) ? ff::App::view : ff::App::render;
    auto parsed = ff::parse_command_line(app, argv);
    if (!ff_fuzz::accepted(parsed)) return 0;
    const ff::CommandLine& o = *parsed;
    if (o.help) return 0;
    ff_fuzz::check(!o.output.empty() && (app == ff::App::view || o.frames > 0));
    // What the parser accepts, validate() accepts as far as it can tell without a device.
    ff_fuzz::check(ff::check_setting_ranges(o.settings).has_value());
    ff_fuzz::check(!o.width || *o.width > 0);
    ff_fuzz::check(!o.height || *o.height > 0);
    ff_fuzz::check(o.settings.fragment_budget > 0);
    ff_fuzz::check(std::isfinite(o.settings.lod_px) && o.settings.lod_px > 0.0f && o.settings.lod_px <= 64.0f);
    ff_fuzz::check(std::isfinite(o.settings.dom_growth) && std::isfinite(o.settings.dom_spacing));
    return 0;
}
