// AMD TressFX .tfx reader (versions 3.x and 4.x), little-endian.
//
// 4.x: a 160-byte header
//     float version; uint32 numHairStrands; uint32 numVerticesPerStrand;
//     uint32 offsetVertexPosition, offsetStrandUV, offsetVertexUV, offsetStrandThickness, offsetVertexColor;
//     uint32 reserved[32];
// Offsets are byte offsets from the start of the file, 0 where the array is absent. Positions are float4
// (xyz + w, a "fixed vertex" flag that is ignored here), numHairStrands * numVerticesPerStrand, root first.
// Strand thickness, where present, is one float per strand.
//
// Strict, like the .hair reader: every array must be 4-byte aligned, within the file, clear of the header and
// of the other arrays, and together they must end exactly at the end of the file (every real file does). A
// header whose counts are too small is refused rather than read in part. The vertex-colour array, whose
// element size is not documented, is taken to run to the end of the file, so it must be the last array.
//
// 3.x: a 296-byte header. Worked out from the real bear_v3.tfx (no specification at hand): bytes 0..11 hold
// version, numHairStrands and numVerticesPerStrand as in 4.x; the uint32 at byte 144 is the byte offset of the
// positions (296 there, right after the header), which are float3; the rest of that header is zero in the
// sample and is not interpreted. The file is exactly 296 + strands * vertices * 12 bytes. 3.x thickness is not
// read (its location is unknown), so thickness stays empty.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/result.h"
#include "scene/geometry.h"

namespace ff {

inline constexpr size_t tfx4_header_size = 160;
inline constexpr size_t tfx3_header_size = 296;
inline constexpr size_t tfx3_offset_positions_at = 144;  // byte position of the 3.x positions offset field

// Every strand gets numVerticesPerStrand points. thickness is per point (each strand's value repeated) when the
// file has a strand thickness array, else empty; transparency and color are left empty.
Result<StrandSet> read_tfx_file(const std::filesystem::path& path);
Result<StrandSet> parse_tfx_bytes(std::span<const uint8_t> bytes, const std::string& name_for_messages);

}  // namespace ff
