// The picture on screen: a rendered frame (linear, premultiplied RGBA floats) scaled to the window and encoded
// as 8-bit sRGB in the swapchain's byte order, on the CPU. At 640x360 it costs about a millisecond here, less
// than one copy through the device would, so it stays on the window thread.
#pragma once

#include <cstdint>
#include <vector>

#include "io/image_io.h"

namespace ff::view {

class DisplayEncoder {
public:
    DisplayEncoder();
    // `out` becomes width x height x 4 bytes: B,G,R,A when `bgra`, else R,G,B,A. Nearest-neighbour scaling
    // (previews are a whole fraction of the window; a stretched stale frame is only up until the next one).
    // Premultiplied colour is the picture over black, which is what a window without transparency shows.
    void encode(const FrameImage& image, uint32_t width, uint32_t height, bool bgra, std::vector<uint8_t>& out) const;

private:
    uint8_t srgb(float v) const {
        if (!(v > 0.0f)) return 0;  // also NaN
        return v >= 1.0f ? 255 : table_[int(v * steps + 0.5f)];
    }
    // Linear -> 8-bit sRGB by table: a pow per channel would cost more than a small preview's strand pass.
    static constexpr int steps = 16384;
    uint8_t table_[steps + 1];
};

}  // namespace ff::view
