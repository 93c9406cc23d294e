// Cem Yuksel's .hair format (http://www.cemyuksel.com/research/hairmodels/), reader and writer.
//
// Layout (little-endian): a 128-byte header
//     char magic[4] = "HAIR"; uint32 hair_count; uint32 point_count; uint32 flags;
//     uint32 default_segments; float default_thickness; float default_transparency;
//     float default_color[3]; char info[88];
// followed by the arrays that flags marks present, in this order:
//     bit 0 segments     uint16 per hair: that hair's SEGMENT count (its point count is segments + 1)
//     bit 1 points       float3 per point (required)
//     bit 2 thickness    float per point
//     bit 3 transparency float per point
//     bit 4 colour       float3 per point
// Without the segments array every hair has default_segments segments.
//
// The reader accepts a file only when its size is exactly the header plus the arrays the header describes, so
// truncation and trailing bytes are both errors. Every count is checked in 64-bit arithmetic against the file
// size before anything is allocated.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/geometry.h"

namespace ff {

inline constexpr size_t hair_header_size = 128;
inline constexpr size_t hair_info_size = 88;

struct HairFile {
    // After reading, thickness/transparency/color always have one entry per point: from the file's arrays
    // where present, else the header defaults. Strands are never empty (a hair has segments + 1 >= 1 points;
    // a hair with 0 segments is a single point and draws nothing).
    StrandSet strands;
    bool has_thickness = false;     // thickness came from (reading) / goes to (writing) a per-point array
    bool has_transparency = false;
    bool has_color = false;
    float default_thickness = 1.0f;
    float default_transparency = 0.0f;
    glm::vec3 default_color{1.0f};
    std::string info;  // at most 88 bytes; the reader stops at the first NUL
};

// Reads and validates a whole file. Errors are one line: "<file>: <field>: <what>".
Result<HairFile> read_hair_file(const std::filesystem::path& path);

// The same on bytes already in memory; name_for_messages is the "<file>" part of error messages.
Result<HairFile> parse_hair_bytes(std::span<const uint8_t> bytes, const std::string& name_for_messages);

// Writes the segments and points arrays always and the thickness/transparency/colour arrays where has_* is set
// (they must then have one entry per point). The data is written to "<path>.tmp" and renamed onto path, so a
// failure never leaves a partial file at path (and the temporary is removed).
Result<void> write_hair_file(const std::filesystem::path& path, const HairFile& hair);

// The bytes write_hair_file would write (exposed for tests and in-memory round trips).
Result<std::vector<uint8_t>> encode_hair_bytes(const HairFile& hair, const std::string& name_for_messages);

}  // namespace ff
