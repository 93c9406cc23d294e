// Shadow buffers (seed 13.3.3.1), one per light: the hairless depth map (meshes rasterized from the
// light), the hair depth map (segments drawn as lines by a compute shader), and their per-texel
// minimum, the composite scene-and-hair buffer that every other pass reads through PCF.
// The three live in three buffers, light i at texel offset i * res * res.
#pragma once

#include "render/gpu_scene.h"

namespace ff {

class ShadowPass {
public:
    static Result<ShadowPass> create(vk::Context& ctx, uint32_t res, uint32_t lights);

    // Hairless depth maps; only needed again when the meshes or lights change.
    void record_mesh(VkCommandBuffer cmd, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene);
    // Hair depth maps and the composite (with draw_hair false the composite is the hairless map).
    void record_hair(VkCommandBuffer cmd, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene,
                     bool draw_hair);

    vk::Buffer mesh_depth, hair_depth, composite;
    uint32_t res = 0, lights = 0;

private:
    vk::Context* ctx_ = nullptr;
    vk::Image depth_image_;
    vk::Pipeline mesh_, hair_, composite_;
};

}  // namespace ff
