// TressFX reader: parse_tfx_bytes on arbitrary bytes. An accepted file must give a consistent StrandSet.
#include <cstdint>
#include <span>

#include "fuzz_support.h"
#include "scene/tfx_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto parsed = ff::parse_tfx_bytes(std::span<const uint8_t>(data, size), "fuzz.tfx");
    if (!ff_fuzz::accepted(parsed)) return 0;
    const ff::StrandSet& s = *parsed;
    if (s.first.empty() || s.first.front() != 0 || s.first.back() != s.points.size()) __builtin_trap();
    if (!s.thickness.empty() && s.thickness.size() != s.points.size()) __builtin_trap();
    return 0;
}
