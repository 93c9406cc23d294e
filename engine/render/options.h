// The render settings' option table: for each setting a user can give, its flag, value form and range, help
// text and the RenderSettings field it sets. Both apps parse their command lines from it (apps/command_line.h
// adds their own options), --help and the usage synopsis are printed from it, and validate() checks a
// RenderSettings against the same ranges, so a range is written once.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/result.h"
#include "render/settings.h"

namespace ff {

namespace vk {
class Context;
}

// One command-line option acting on a `Target` (RenderSettings here; the apps' CommandLine adds theirs).
template <class Target>
struct Option {
    std::string_view flags;    // "--pcf", or "-o, --output": the last is the long name used in errors
    std::string_view metavar;  // "K", "on|off"; empty for a switch, which takes no value
    std::string_view help;     // one or more lines ('\n'), without indentation
    // Applies the value (nullptr for a switch) to the target; on failure, what the option expects
    // ("an integer in 1..15"), and the target is unchanged.
    std::function<std::optional<std::string>(const char* value, Target&)> set;
    // For validate(): what is wrong with the target's current value, if anything ("40 is outside 1..15").
    std::function<std::optional<std::string>(const Target&)> check = {};

    std::string_view name() const {
        size_t comma = flags.rfind(", ");
        return comma == std::string_view::npos ? flags : flags.substr(comma + 2);
    }
};

using SettingOption = Option<RenderSettings>;

// The table, in the order --help lists it.
std::span<const SettingOption> setting_options();

// The settings' ranges (the table's checks): the first value out of range, named by its flag
// ("--pcf: 40 is outside 1..15"). No device needed.
Result<void> check_setting_ranges(const RenderSettings& settings);

// Every check of a RenderSettings before a renderer is made: the table's ranges, then what the device
// must hold for them (ray queries if asked for; shadow and deep-opacity maps for `lights` lights within
// the image and storage-buffer limits; the fragment budget's minimum). Errors name the flag.
Result<void> validate(const RenderSettings& settings, const vk::Context& ctx, uint32_t lights = 1);

// The settings a renderer uses on this device for `lights` lights: a default deep-opacity resolution
// (dom_res_auto) is halved until the lights' maps fit one storage buffer (8 lights on lavapipe: 512^2);
// everything the user set stays as it is (validate() then says what does not fit). Without hair shadows
// (or hair) the hair-shadow mode is binary: no deep opacity maps are made for a frame that reads none.
RenderSettings fit_to_device(const RenderSettings& settings, const vk::Context& ctx, uint32_t lights);

// "  --pcf K                  help line 1\n                           help line 2\n": the usage text's
// block for one option (the flags and metavar in a 25-character column).
std::string option_usage(std::string_view flags, std::string_view metavar, std::string_view help);

// Applies a --hair-shadows value, as both apps spell it: binary, dom or none (on and off are kept as older
// spellings of binary and none). False, with `settings` untouched, for anything else.
bool set_hair_shadows(std::string_view mode, RenderSettings& settings);

// Parses a whole unsigned decimal (no sign, no spaces, at most 2^32 - 1).
bool parse_uint(const char* text, uint32_t& out);
// Parses a whole finite float.
bool parse_float(const char* text, float& out);

}  // namespace ff
