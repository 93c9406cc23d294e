// Resolve pass (seed Eq. 13.5): per pixel, sort the band's fragments by depth and blend them back to
// front over the hairless layer, then composite over the background.
#pragma once

#include "vk/resources.h"

namespace ff {

class ResolvePass {
public:
    // max_per_pixel: fragments sorted exactly per pixel (a specialization constant of the shader).
    static Result<ResolvePass> create(vk::Context& ctx, uint32_t max_per_pixel);
    // The band's lists (StrandPass's heads, nodes and counters; the pool holds `capacity` nodes) over the hairless
    // layer, for an image `width` pixels wide.
    struct Lists {
        const vk::Buffer &heads, &nodes, &stats;
        uint32_t capacity, width;
    };
    void record_band(VkCommandBuffer cmd, const vk::Buffer& frame, const vk::Buffer& surface_color,
                     const vk::Buffer& surface_depth, const Lists& lists, const vk::Buffer& out_color,
                     const vk::Buffer& out_depth, uint32_t y0, uint32_t y1, uint32_t stats_slot,
                     uint32_t method);  // FF_HAIR_*

private:
    vk::Pipeline pipeline_;
};

}  // namespace ff
