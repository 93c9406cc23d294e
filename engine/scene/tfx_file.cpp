#include "scene/tfx_file.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

#include "io/file_read.h"

namespace ff {
namespace {

uint32_t load_u32(const uint8_t* p) {
    return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
float load_f32(const uint8_t* p) { return std::bit_cast<float>(load_u32(p)); }

std::string num(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string num(uint64_t v) { return std::to_string(v); }

// An array at `offset` of `bytes` bytes must start at or after the header and end within the file. All math is
// 64-bit on 32-bit inputs times small strides, so it cannot overflow.
std::string check_range(uint64_t offset, uint64_t bytes, uint64_t header, uint64_t file_size) {
    if (offset < header)
        return "offset " + num(offset) + " points into the " + num(header) + "-byte header";
    if (offset > file_size || bytes > file_size - offset)
        return "array of " + num(bytes) + " bytes at offset " + num(offset) + " runs past the end of the " +
               num(file_size) + "-byte file";
    return {};
}

}  // namespace

Result<StrandSet> parse_tfx_bytes(std::span<const uint8_t> bytes, const std::string& name) {
    const std::string prefix = name + ": ";
    const uint64_t size = bytes.size();
    if (size < 12) return fail(prefix + "header: file is " + num(size) + " bytes, too short for a TressFX header");
    const uint8_t* h = bytes.data();
    const float version = load_f32(h);
    int major = 0;
    if (std::isfinite(version) && version >= 3.0f && version < 4.0f) major = 3;
    else if (std::isfinite(version) && version >= 4.0f && version < 5.0f) major = 4;
    else
        return fail(prefix + "version: " + num(double(version)) + " is not a supported TressFX version (3.x or 4.x)");
    const uint64_t header = major == 3 ? tfx3_header_size : tfx4_header_size;
    if (size < header)
        return fail(prefix + "header: file is " + num(size) + " bytes, shorter than the " + num(header) +
                    "-byte TressFX " + num(uint64_t(major)) + ".x header");

    const uint64_t strands = load_u32(h + 4);
    const uint64_t per_strand = load_u32(h + 8);
    if (strands == 0) return fail(prefix + "numHairStrands: 0, the file has no strands");
    if (per_strand < 2)
        return fail(prefix + "numVerticesPerStrand: " + num(per_strand) + ", a strand needs at least 2 vertices");
    const uint64_t vertices = strands * per_strand;  // < 2^64: both factors < 2^32
    if (vertices > UINT32_MAX)
        return fail(prefix + "numHairStrands: " + num(strands) + " strands of " + num(per_strand) +
                    " vertices exceed 2^32-1 points");

    const uint64_t stride = major == 3 ? 12 : 16;
    // Every array the header names, the positions first. Each must be 4-byte aligned (they hold floats), lie
    // between the header and the end of the file, not overlap another, and together they must account for the
    // whole file, as in every file TressFX's exporters write: a count that is too small would otherwise
    // leave part of the file silently unread. Arrays this reader does not use are checked the same way, so a
    // corrupt header is reported rather than half-read.
    struct Array {
        const char* field;
        uint64_t offset, bytes;
        bool open_ended = false;  // element size not documented: runs to the end of the file
    };
    std::vector<Array> arrays;
    const uint64_t off_positions = load_u32(h + (major == 3 ? tfx3_offset_positions_at : 12));
    if (off_positions == 0) return fail(prefix + "offsetVertexPosition: 0, the file has no positions");
    arrays.push_back({"offsetVertexPosition", off_positions, vertices * stride});
    uint64_t off_thickness = 0;
    if (major == 4) {
        const Array optional[] = {
            {"offsetStrandUV", load_u32(h + 16), strands * 8},
            {"offsetVertexUV", load_u32(h + 20), vertices * 8},
            {"offsetStrandThickness", load_u32(h + 24), strands * 4},
            {"offsetVertexColor", load_u32(h + 28), 0, true},
        };
        for (const Array& o : optional)
            if (o.offset != 0) arrays.push_back(o);
        off_thickness = load_u32(h + 24);
    }
    for (Array& a : arrays) {
        if (a.offset % 4 != 0) return fail(prefix + a.field + ": " + num(a.offset) + " is not a multiple of 4");
        if (a.open_ended && a.offset <= size) a.bytes = size - a.offset;
        if (auto what = check_range(a.offset, a.bytes, header, size); !what.empty())
            return fail(prefix + a.field + ": " + what);
    }
    std::ranges::sort(arrays, {}, &Array::offset);
    for (size_t i = 1; i < arrays.size(); ++i) {
        const Array &p = arrays[i - 1], &a = arrays[i];
        if (a.offset < p.offset + p.bytes)
            return fail(prefix + a.field + ": the array at byte " + num(a.offset) + " overlaps " + p.field +
                        "'s (bytes " + num(p.offset) + " to " + num(p.offset + p.bytes) + ")");
    }
    const uint64_t end = arrays.back().offset + arrays.back().bytes;
    if (end != size)
        return fail(prefix + "file: " + num(size) + " bytes, but its arrays end at byte " + num(end) + ": " +
                    num(size - end) + " bytes unaccounted for (numHairStrands " + num(strands) +
                    " or numVerticesPerStrand " + num(per_strand) + " does not match the file)");

    // Sizes are bounded by the file size now, so allocation is safe.
    StrandSet s;
    s.first.resize(strands + 1);
    for (uint64_t i = 0; i <= strands; ++i) s.first[i] = uint32_t(i * per_strand);
    s.points.resize(vertices);
    static const char* const axis[] = {"x", "y", "z"};
    for (uint64_t i = 0; i < vertices; ++i) {
        const uint8_t* p = h + off_positions + i * stride;
        for (int c = 0; c < 3; ++c) {
            const float v = load_f32(p + 4 * c);
            if (!std::isfinite(v))
                return fail(prefix + "positions[" + num(i) + "]." + axis[c] + ": not a finite number (strand " +
                            num(i / per_strand) + ")");
            s.points[i][c] = v;
        }
    }
    if (off_thickness != 0) {
        s.thickness.resize(vertices);
        for (uint64_t i = 0; i < strands; ++i) {
            const float t = load_f32(h + off_thickness + 4 * i);
            if (!std::isfinite(t) || t < 0.0f)
                return fail(prefix + "thickness[" + num(i) + "]: " + num(double(t)) +
                            " is not a finite non-negative number");
            for (uint64_t k = 0; k < per_strand; ++k) s.thickness[i * per_strand + k] = t;
        }
    }
    return s;
}

Result<StrandSet> read_tfx_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto bytes = read_regular_file(path, max_strand_file_bytes);
    if (!bytes) return fail(name + ": file: " + bytes.error().message);
    return parse_tfx_bytes(*bytes, name);
}

}  // namespace ff
