// Level of detail (shaders/lod.comp): the camera's draw list, with strands outside the view culled,
// thin strands stochastically thinned and widened, and polylines simplified, all from one
// screen-space error setting (RenderSettings::lod_px). The deep opacity maps thin their light views
// in their own walk (shadow_hair.comp) by the same per-strand keys.
#pragma once

#include <vector>

#include "render/gpu_scene.h"

namespace ff {

struct LodCounts {  // the counters (FF_LOD_*), read back after the frame
    uint64_t segments = 0, strands = 0, culled = 0, thinned = 0, simplified = 0;
};

class LodPass {
public:
    static Result<LodPass> create(vk::Context& ctx, const GpuScene& scene);
    // Builds the list for the frame's camera; lod_px in pixels.
    void record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, float lod_px);
    const DrawList& list() const { return list_; }
    LodCounts counts() const;

private:
    DrawList list_;
    vk::Pipeline pipeline_;
};

}  // namespace ff
