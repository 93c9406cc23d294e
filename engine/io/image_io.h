// Writing and reading rendered frames (OpenImageIO).
// .png: 8-bit sRGB with straight alpha, for viewing. .exr: float linear premultiplied RGBA plus Z, for analysis.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "io/output_file.h"

namespace ff {

struct FrameImage {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec4> rgba;  // linear, premultiplied, composited over the background; row 0 = top
    std::vector<float> depth;     // distance along the primary ray, +inf where nothing; empty = no depth
};

// Writes by extension (case-insensitive): .png or .exr; anything else is an error. The file appears complete or not
// at all: it is written under a temporary name in the same folder and renamed into place. depth may be empty
// (no Z channel in an EXR; a PNG never has one); otherwise it must have width * height entries, like rgba.
Result<void> write_frame(const std::filesystem::path& path, const FrameImage& frame);

// The same write, left under its temporary name until the caller commits it: for writing several outputs and
// then moving them all into place. `layers` (.exr only): more RGBA layers of the same size, written as channels
// "NAME.R", "NAME.G", "NAME.B", "NAME.A" after the main image's (OpenEXR's layer convention).
struct ImageLayer {
    std::string name;
    const FrameImage* image = nullptr;
};
Result<StagedFile> stage_frame(const std::filesystem::path& path, const FrameImage& frame,
                               const std::vector<ImageLayer>& layers = {});

// What can be checked before rendering: a .png or .exr extension, and check_output_path (output_file.h).
Result<void> check_frame_path(const std::filesystem::path& path);

// Reads a .png (converted to linear premultiplied; depth stays empty) or an .exr (depth filled from a "Z" channel
// when there is one, else empty). Gray and gray+alpha PNGs are expanded to RGB; a missing alpha reads as 1.
Result<FrameImage> read_frame(const std::filesystem::path& path);

// The sRGB transfer functions (IEC 61966-2-1), not a 2.2 gamma. No clamping: callers clamp to [0, 1] as needed.
inline float srgb_encode(float linear) {
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}
inline float srgb_decode(float encoded) {
    return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

}  // namespace ff
