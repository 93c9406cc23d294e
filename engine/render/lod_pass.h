// Level of detail (shaders/lod.comp): per view — the camera and each light's shadow buffer — a draw
// list with strands outside the view culled, thin strands stochastically thinned and widened, and
// polylines simplified, all from one screen-space error setting (RenderSettings::lod_px).
#pragma once

#include <vector>

#include "render/gpu_scene.h"

namespace ff {

struct LodCounts {  // one view's counters (FF_LOD_*), read back after the frame
    uint64_t segments = 0, strands = 0, culled = 0, thinned = 0, simplified = 0;
};

class LodPass {
public:
    // views = 1 + number of lights.
    static Result<LodPass> create(vk::Context& ctx, const GpuScene& scene, uint32_t views);
    // Builds view v's list (0 = camera, 1 + i = light i); lod_px in that view's pixels (texels);
    // thin: stochastic thinning too (views where coverage is what counts).
    void record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t view, float lod_px,
                bool thin);
    const DrawList& list(uint32_t view) const { return lists_[view]; }
    LodCounts counts(uint32_t view) const;

private:
    std::vector<DrawList> lists_;
    vk::Pipeline pipeline_;
};

}  // namespace ff
