// Surface pass: hairless surfaces ray traced in a compute shader, by ray queries against the
// TLAS or by the CPU-built BVH, shaded with composite-shadow PCF. Writes the hairless layer
// (premultiplied colour, coverage) and its depth (distance along the primary ray).
#pragma once

#include "render/gpu_scene.h"
#include "render/settings.h"

namespace ff {

class SurfacePass {
public:
    static Result<SurfacePass> create(vk::Context& ctx, bool ray_query);
    // shadow: the composite shadow buffers; opacity: the deep opacity maps (ShadowPass's).
    void record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const vk::Buffer& shadow,
                const vk::Buffer& opacity, const vk::Buffer& color, const vk::Buffer& depth, uint32_t width,
                uint32_t height);
    bool ray_query = false;

private:
    vk::Pipeline pipeline_;
};

}  // namespace ff
