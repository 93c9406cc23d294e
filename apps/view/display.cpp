#include "display.h"

#include <algorithm>
#include <cmath>

namespace ff::view {

DisplayEncoder::DisplayEncoder() {
    for (int i = 0; i <= steps; ++i)
        table_[i] = uint8_t(std::lround(std::clamp(srgb_encode(float(i) / steps), 0.0f, 1.0f) * 255.0f));
}

void DisplayEncoder::encode(const FrameImage& image, uint32_t width, uint32_t height, bool bgra,
                            std::vector<uint8_t>& out) const {
    out.assign(size_t(width) * height * 4, 0);
    if (image.width == 0 || image.height == 0) return;
    std::vector<uint32_t> sx(width);
    for (uint32_t x = 0; x < width; ++x) sx[x] = uint32_t(uint64_t(x) * image.width / width);
    const int r = bgra ? 2 : 0, b = 2 - r;
    for (uint32_t y = 0; y < height; ++y) {
        const glm::vec4* src = image.rgba.data() + size_t(uint64_t(y) * image.height / height) * image.width;
        uint8_t* dst = out.data() + size_t(y) * width * 4;
        for (uint32_t x = 0; x < width; ++x, dst += 4) {
            const glm::vec4& p = src[sx[x]];
            dst[r] = srgb(p.r);
            dst[1] = srgb(p.g);
            dst[b] = srgb(p.b);
            dst[3] = 255;
        }
    }
}

}  // namespace ff::view
