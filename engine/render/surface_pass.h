// Surface pass: hairless surfaces ray traced in a compute shader, by ray queries against the
// TLAS or by the CPU-built BVH, shaded with composite-shadow PCF. Writes the hairless layer
// (premultiplied colour, coverage) and its depth (distance along the primary ray).
// With more than one sample per pixel and SurfaceAa::edges, every pixel is sampled once first, and only the
// pixels at an edge of that image (surface_edges.comp) are sampled spp x spp times.
#pragma once

#include "render/gpu_scene.h"
#include "render/settings.h"

namespace ff {

class SurfacePass {
public:
    static Result<SurfacePass> create(vk::Context& ctx, bool ray_query, uint32_t width, uint32_t height);
    // shadow: the composite shadow buffers; opacity: the deep opacity maps (ShadowPass's). spp: samples per pixel
    // per axis.
    void record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const vk::Buffer& shadow,
                const vk::Buffer& opacity, const vk::Buffer& color, const vk::Buffer& depth, uint32_t width,
                uint32_t height, uint32_t spp, SurfaceAa aa);
    // After the frame's submission: the pixels its surface pass sampled spp x spp times (the listed edge pixels;
    // every pixel with SurfaceAa::all; none with spp 1).
    uint64_t refined_pixels() const;
    bool ray_query = false;

private:
    vk::Pipeline pipeline_, edges_;
    vk::Buffer list_;     // surface_edges.comp's pixels (ff_shared.h FF_EDGES_*)
    vk::Buffer counted_;  // host-visible copy of the list's count
    uint64_t last_refined_ = 0;
    bool last_listed_ = false;
};

}  // namespace ff
