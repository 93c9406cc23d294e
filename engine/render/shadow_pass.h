// Shadow buffers (seed 13.3.3.1), one per light: the hairless depth map (meshes rasterized from the
// light), the hair depth map (segments drawn as lines by a compute shader), and their per-texel
// minimum, the composite scene-and-hair buffer that every other pass reads through PCF.
// The three live in three buffers, light i at texel offset i * res * res (hair maps: i * hair_res^2).
#pragma once

#include "render/gpu_scene.h"

namespace ff {

class ShadowPass {
public:
    // res: the hairless and composite maps; hair_res: the hair maps (must equal res without deep
    // opacity maps). dom_layers > 0 also allocates deep opacity maps with that many layers.
    // dom_tile: deep opacity keeps the nearest hair depth per dom_tile x dom_tile hair texels.
    static Result<ShadowPass> create(vk::Context& ctx, uint32_t res, uint32_t hair_res, uint32_t lights,
                                     uint32_t dom_layers, uint32_t dom_tile = 1);

    // Hairless depth maps; only needed again when the meshes or lights change.
    void record_mesh(VkCommandBuffer cmd, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene);
    // Hair depth maps, deep opacity maps (mode FF_HAIR_SHADOWS_DOM) and the composite buffer. The
    // composite holds hair only in the binary mode; otherwise it is the hairless map (with deep
    // opacity maps the hair's shadow is the separate transmittance).
    // lists[i]: light i's draw list (full detail, or the level-of-detail pass's).
    void record_hair(VkCommandBuffer cmd, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene,
                     const std::vector<const DrawList*>& lists, uint32_t mode);

    vk::Buffer mesh_depth, hair_depth, composite;
    vk::Buffer opacity;  // deep opacity maps: [light][texel] records (ff_shared.h FF_DOM_RECORD)
    uint32_t res = 0, hair_res = 0, lights = 0, dom_layers = 0, dom_tile = 1;

private:
    vk::Context* ctx_ = nullptr;
    vk::Image depth_image_;
    vk::Pipeline mesh_, hair_, composite_;
    uint32_t mode_ = 0;
};

}  // namespace ff
