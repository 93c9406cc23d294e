// .hair reader: parse_hair_bytes on arbitrary bytes; an accepted file must survive a round trip through the
// writer (encode_hair_bytes) and the reader again with the same strands, bit for bit.
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_support.h"
#include "scene/hair_file.h"

namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto parsed = ff::parse_hair_bytes(std::span<const uint8_t>(data, size), "fuzz.hair");
    if (!ff_fuzz::accepted(parsed)) return 0;
    const ff::HairFile& h = *parsed;

    auto encoded = ff::encode_hair_bytes(h, "fuzz.hair");
    if (!encoded) {
        ff_fuzz::check_message(encoded.error());
        // The one thing the reader accepts that the writer cannot store: a hair of more than 65535 segments,
        // possible only in a file without a segments array (default_segments applies to every hair).
        for (size_t s = 0; s < h.strands.strand_count(); ++s)
            if (h.strands.first[s + 1] - h.strands.first[s] > 65536u) return 0;
        __builtin_trap();
    }
    auto again = ff::parse_hair_bytes(*encoded, "fuzz.hair");
    if (!again) __builtin_trap();
    const ff::StrandSet &a = h.strands, &b = again->strands;
    if (a.point_count() != b.point_count() || a.first != b.first) __builtin_trap();
    if (!same_bits(a.points, b.points) || !same_bits(a.thickness, b.thickness) ||
        !same_bits(a.transparency, b.transparency) || !same_bits(a.color, b.color))
        __builtin_trap();
    if (h.has_thickness != again->has_thickness || h.has_transparency != again->has_transparency ||
        h.has_color != again->has_color || h.info != again->info)
        __builtin_trap();
    return 0;
}
