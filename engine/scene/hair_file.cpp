#include "scene/hair_file.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "io/file_read.h"
#include "scene/generators.h"

namespace ff {
namespace {

constexpr uint32_t flag_segments = 1u << 0;
constexpr uint32_t flag_points = 1u << 1;
constexpr uint32_t flag_thickness = 1u << 2;
constexpr uint32_t flag_transparency = 1u << 3;
constexpr uint32_t flag_color = 1u << 4;

// Little-endian decoding by bytes, so the reader is correct on any host byte order. Callers have
// bounds-checked offset + width against the buffer.
uint16_t load_u16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
uint32_t load_u32(const uint8_t* p) {
    return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
float load_f32(const uint8_t* p) { return std::bit_cast<float>(load_u32(p)); }

void store_u16(std::vector<uint8_t>& out, uint16_t v) {
    out.push_back(uint8_t(v));
    out.push_back(uint8_t(v >> 8));
}
void store_u32(std::vector<uint8_t>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
void store_f32(std::vector<uint8_t>& out, float v) { store_u32(out, std::bit_cast<uint32_t>(v)); }

std::string num(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string num(uint64_t v) { return std::to_string(v); }

const char* axis_name(int c) { return c == 0 ? "x" : c == 1 ? "y" : "z"; }

// Checks one attribute value; returns an empty string when it is acceptable, else "<what>".
std::string check_thickness(float t) {
    if (!std::isfinite(t)) return "not a finite number";
    if (t < 0.0f) return num(double(t)) + " is negative";
    return {};
}
std::string check_transparency(float t) {
    if (!std::isfinite(t)) return "not a finite number";
    if (t < 0.0f || t > 1.0f) return num(double(t)) + " is outside [0, 1]";
    return {};
}
std::string check_color_component(float c) {
    if (!std::isfinite(c)) return "not a finite number";
    if (c < 0.0f) return num(double(c)) + " is negative";
    return {};
}

}  // namespace

Result<HairFile> parse_hair_bytes(std::span<const uint8_t> bytes, const std::string& name) {
    const std::string prefix = name + ": ";
    const uint64_t size = bytes.size();
    if (size < hair_header_size)
        return fail(prefix + "header: file is " + num(size) + " bytes, shorter than the 128-byte header");
    const uint8_t* h = bytes.data();
    if (std::memcmp(h, "HAIR", 4) != 0) {
        std::string got;
        for (int i = 0; i < 4; ++i) {
            char c = char(h[i]);
            got += (c >= 32 && c < 127) ? std::string(1, c) : "\\x" + num(uint64_t(h[i]));
        }
        return fail(prefix + "header: bad magic \"" + got + "\", expected \"HAIR\" (not a .hair file)");
    }
    const uint32_t hair_count = load_u32(h + 4);
    const uint32_t point_count = load_u32(h + 8);
    const uint32_t flags = load_u32(h + 12);
    const uint32_t default_segments = load_u32(h + 16);

    HairFile out;
    out.default_thickness = load_f32(h + 20);
    out.default_transparency = load_f32(h + 24);
    out.default_color = {load_f32(h + 28), load_f32(h + 32), load_f32(h + 36)};
    const char* info = reinterpret_cast<const char*>(h + 40);
    out.info.assign(info, strnlen(info, hair_info_size));
    out.has_thickness = (flags & flag_thickness) != 0;
    out.has_transparency = (flags & flag_transparency) != 0;
    out.has_color = (flags & flag_color) != 0;
    const bool has_segments = (flags & flag_segments) != 0;

    if (!(flags & flag_points))
        return fail(prefix + "flags: the points array is absent (bit 1 clear); a .hair file must have points");

    // Header-only consistency first: with no segments array every hair has default_segments + 1 points. The
    // product is at most (2^32 - 1) * 2^32 < 2^64, so 64-bit arithmetic is exact.
    if (!has_segments) {
        const uint64_t per_hair = uint64_t(default_segments) + 1;
        const uint64_t expect = per_hair * hair_count;
        if (expect != point_count)
            return fail(prefix + "point_count: header says " + num(uint64_t(point_count)) + " points but " +
                        num(uint64_t(hair_count)) + " hairs of default_segments " + num(uint64_t(default_segments)) +
                        " need " + num(expect));
    }

    // Exact size the arrays need; every term is < 2^32 * 12, so the sum cannot overflow 64 bits.
    const uint64_t pc = point_count;
    uint64_t need = hair_header_size;
    const uint64_t off_segments = need;
    if (has_segments) need += uint64_t(hair_count) * 2;
    const uint64_t off_points = need;
    need += pc * 12;
    const uint64_t off_thickness = need;
    if (out.has_thickness) need += pc * 4;
    const uint64_t off_transparency = need;
    if (out.has_transparency) need += pc * 4;
    const uint64_t off_color = need;
    if (out.has_color) need += pc * 12;
    if (size != need)
        return fail(prefix + "size: file size " + num(size) + " does not match the " + num(need) +
                    " bytes the header's arrays need" + (size < need ? " (truncated)" : " (trailing bytes)"));

    // From here on every count is bounded by the file size, so allocating from it is safe.
    StrandSet& s = out.strands;
    s.first.clear();
    s.first.reserve(size_t(hair_count) + 1);
    s.first.push_back(0);
    if (has_segments) {
        uint64_t sum = 0;
        for (uint32_t i = 0; i < hair_count; ++i) {
            sum += uint64_t(load_u16(h + off_segments + 2 * uint64_t(i))) + 1;
            // sum <= 65536 * 2^32 fits; clamp what we store so first[] stays meaningful until the check below.
            s.first.push_back(uint32_t(std::min<uint64_t>(sum, UINT32_MAX)));
        }
        if (sum != point_count)
            return fail(prefix + "point_count: header says " + num(pc) + " points but the segments array sums to " +
                        num(sum));
    } else {
        // hair_count * (default_segments + 1) == point_count was checked above, so this fits 32 bits.
        for (uint32_t i = 0; i < hair_count; ++i)
            s.first.push_back(uint32_t((uint64_t(i) + 1) * (uint64_t(default_segments) + 1)));
    }

    s.points.resize(pc);
    for (uint64_t i = 0; i < pc; ++i) {
        for (int c = 0; c < 3; ++c) {
            float v = load_f32(h + off_points + 12 * i + 4 * c);
            if (!std::isfinite(v))
                return fail(prefix + "points[" + num(i) + "]." + axis_name(c) + ": not a finite number");
            s.points[i][c] = v;
        }
    }

    if (out.has_thickness) {
        s.thickness.resize(pc);
        for (uint64_t i = 0; i < pc; ++i) {
            float v = load_f32(h + off_thickness + 4 * i);
            if (auto what = check_thickness(v); !what.empty())
                return fail(prefix + "thickness[" + num(i) + "]: " + what);
            s.thickness[i] = v;
        }
    } else {
        if (auto what = check_thickness(out.default_thickness); !what.empty())
            return fail(prefix + "default_thickness: " + what);
        s.thickness.assign(pc, out.default_thickness);
    }

    if (out.has_transparency) {
        s.transparency.resize(pc);
        for (uint64_t i = 0; i < pc; ++i) {
            float v = load_f32(h + off_transparency + 4 * i);
            if (auto what = check_transparency(v); !what.empty())
                return fail(prefix + "transparency[" + num(i) + "]: " + what);
            s.transparency[i] = v;
        }
    } else {
        if (auto what = check_transparency(out.default_transparency); !what.empty())
            return fail(prefix + "default_transparency: " + what);
        s.transparency.assign(pc, out.default_transparency);
    }

    if (out.has_color) {
        s.color.resize(pc);
        for (uint64_t i = 0; i < pc; ++i) {
            for (int c = 0; c < 3; ++c) {
                float v = load_f32(h + off_color + 12 * i + 4 * c);
                if (auto what = check_color_component(v); !what.empty())
                    return fail(prefix + "color[" + num(i) + "]." + "rgb"[c] + ": " + what);
                s.color[i][c] = v;
            }
        }
    } else {
        for (int c = 0; c < 3; ++c)
            if (auto what = check_color_component(out.default_color[c]); !what.empty())
                return fail(prefix + "default_color." + "rgb"[c] + ": " + what);
        s.color.assign(pc, out.default_color);
    }
    return out;
}

Result<HairFile> read_hair_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto bytes = read_regular_file(path, max_strand_file_bytes);
    if (!bytes) return fail(name + ": file: " + bytes.error().message);
    return parse_hair_bytes(*bytes, name);
}

Result<std::vector<uint8_t>> encode_hair_bytes(const HairFile& hair, const std::string& name) {
    const std::string prefix = name + ": ";
    const StrandSet& s = hair.strands;
    if (auto ok = validate(s, name); !ok) return std::unexpected(ok.error());
    const size_t n_points = s.point_count();
    const size_t n_hairs = s.strand_count();
    if (n_hairs > UINT32_MAX) return fail(prefix + "hair_count: " + num(uint64_t(n_hairs)) + " is more than 2^32-1");
    if (n_points > UINT32_MAX) return fail(prefix + "point_count: " + num(uint64_t(n_points)) + " is more than 2^32-1");
    if (hair.info.size() > hair_info_size)
        return fail(prefix + "info: " + num(uint64_t(hair.info.size())) + " bytes, more than the 88 the header holds");
    if (hair.has_thickness && s.thickness.size() != n_points)
        return fail(prefix + "thickness: has_thickness is set but the array has " + num(uint64_t(s.thickness.size())) +
                    " entries for " + num(uint64_t(n_points)) + " points");
    if (hair.has_transparency && s.transparency.size() != n_points)
        return fail(prefix + "transparency: has_transparency is set but the array has " +
                    num(uint64_t(s.transparency.size())) + " entries for " + num(uint64_t(n_points)) + " points");
    if (hair.has_color && s.color.size() != n_points)
        return fail(prefix + "color: has_color is set but the array has " + num(uint64_t(s.color.size())) +
                    " entries for " + num(uint64_t(n_points)) + " points");
    // The reader would reject these, so the writer refuses to produce them.
    if (!hair.has_thickness)
        if (auto what = check_thickness(hair.default_thickness); !what.empty())
            return fail(prefix + "default_thickness: " + what);
    if (!hair.has_transparency)
        if (auto what = check_transparency(hair.default_transparency); !what.empty())
            return fail(prefix + "default_transparency: " + what);
    if (hair.has_color) {
        for (size_t i = 0; i < n_points; ++i)
            for (int c = 0; c < 3; ++c)
                if (auto what = check_color_component(s.color[i][c]); !what.empty())
                    return fail(prefix + "color[" + num(uint64_t(i)) + "]." + "rgb"[c] + ": " + what);
    }
    if (!hair.has_color)
        for (int c = 0; c < 3; ++c)
            if (auto what = check_color_component(hair.default_color[c]); !what.empty())
                return fail(prefix + "default_color." + "rgb"[c] + ": " + what);

    std::vector<uint8_t> out;
    out.reserve(hair_header_size + n_hairs * 2 + n_points * 32);
    out.insert(out.end(), {'H', 'A', 'I', 'R'});
    store_u32(out, uint32_t(n_hairs));
    store_u32(out, uint32_t(n_points));
    uint32_t flags = flag_segments | flag_points;
    if (hair.has_thickness) flags |= flag_thickness;
    if (hair.has_transparency) flags |= flag_transparency;
    if (hair.has_color) flags |= flag_color;
    store_u32(out, flags);
    // default_segments is unused (the segments array is always written); store the first hair's for readers
    // that look at it anyway.
    store_u32(out, n_hairs && s.first[1] > s.first[0] ? s.first[1] - s.first[0] - 1 : 0);
    store_f32(out, hair.default_thickness);
    store_f32(out, hair.default_transparency);
    for (int c = 0; c < 3; ++c) store_f32(out, hair.default_color[c]);
    const size_t info_at = out.size();
    out.resize(info_at + hair_info_size, 0);
    std::memcpy(out.data() + info_at, hair.info.data(), hair.info.size());

    for (size_t i = 0; i < n_hairs; ++i) {
        const uint32_t points = s.first[i + 1] - s.first[i];
        if (points == 0)
            return fail(prefix + "strands[" + num(uint64_t(i)) + "]: has no points; a .hair hair has at least one");
        if (points - 1 > UINT16_MAX)
            return fail(prefix + "strands[" + num(uint64_t(i)) + "]: " + num(uint64_t(points - 1)) +
                        " segments, more than the 65535 the segments array can store");
        store_u16(out, uint16_t(points - 1));
    }
    for (const auto& p : s.points)
        for (int c = 0; c < 3; ++c) store_f32(out, p[c]);
    if (hair.has_thickness)
        for (float t : s.thickness) store_f32(out, t);
    if (hair.has_transparency)
        for (float t : s.transparency) store_f32(out, t);
    if (hair.has_color)
        for (const auto& c : s.color)
            for (int k = 0; k < 3; ++k) store_f32(out, c[k]);
    return out;
}

Result<void> write_hair_file(const std::filesystem::path& path, const HairFile& hair) {
    const std::string name = path.string();
    FF_TRY(bytes, encode_hair_bytes(hair, name));
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    std::error_code ec;
    {
        std::FILE* f = std::fopen(tmp.string().c_str(), "wb");
        if (!f) return fail(name + ": file: cannot create " + tmp.string() + " (" + std::strerror(errno) + ")");
        const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        const bool flushed = std::fflush(f) == 0;
        const bool closed = std::fclose(f) == 0;
        if (!wrote || !flushed || !closed) {
            std::filesystem::remove(tmp, ec);
            return fail(name + ": file: writing " + tmp.string() + " failed");
        }
    }
    // rename replaces path atomically on POSIX; readers see the old file or the whole new one.
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        return fail(name + ": file: cannot rename " + tmp.string() + " onto it (" + ec.message() + ")");
    }
    return {};
}

}  // namespace ff
