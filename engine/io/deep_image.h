// Deep images for compositing (OpenEXR deep scanlines through OpenImageIO): per pixel, the visible samples front to
// back, each with Z and ZBack (distance along the primary ray, as the flat EXR's Z) and premultiplied RGBA. A
// filiform deep frame holds the strand fragments of the pixel, then the hairless surface as its own sample, then
// the background at the largest finite depth; flattening it ("over", front to back) gives the flat frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "io/image_io.h"
#include "io/output_file.h"

namespace ff {

struct DeepSample {
    float z = 0.0f, zback = 0.0f;
    glm::vec4 rgba{0.0f};  // premultiplied
};

struct DeepImage {
    uint32_t width = 0, height = 0;
    std::vector<uint32_t> first{0};  // pixel p's samples are samples[first[p] .. first[p + 1]), row 0 = top
    std::vector<DeepSample> samples;
    size_t pixel_count() const { return first.size() - 1; }
};

// Written under a temporary name, renamed into place by commit() (output_file.h). Only .exr.
Result<StagedFile> stage_deep(const std::filesystem::path& path, const DeepImage& image);
Result<DeepImage> read_deep(const std::filesystem::path& path);
// Front to back: C = sum_i T_i c_i, A = 1 - prod (1 - a_i), T_i = prod_{j < i} (1 - a_j); depth = the first
// sample's Z (+inf where none).
FrameImage flatten(const DeepImage& image);

}  // namespace ff
