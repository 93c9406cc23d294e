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
    // opacity maps). dom_layers > 0 allocates deep opacity maps with that many layers instead of
    // the hair depth map (their records hold the nearest hair depths).
    static Result<ShadowPass> create(vk::Context& ctx, uint32_t res, uint32_t hair_res, uint32_t lights,
                                     uint32_t dom_layers);

    // Hairless depth maps; only needed again when the meshes or lights change.
    void record_mesh(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene);
    // (The renderer times each record_* call as one step of the frame.)
    // The hair's part, in three steps (each its own pass in --stats), every strand drawn; thin_px > 0
    // thins the deep opacity maps' light views stochastically at that width in texels (thinning.glsl):
    //  record_hair_depth: the hair depth maps (nearest hair per texel); with mode
    //    FF_HAIR_SHADOWS_NONE they are only cleared;
    //  record_hair_opacity: the deep opacity layers, counted from those depths (FF_HAIR_SHADOWS_DOM);
    //  record_composite: the composite buffer, which holds hair only in the binary mode (otherwise
    //    it is the hairless map: deep opacity's hair shadow is the separate transmittance), and the
    //    deep-opacity records' nearest depths and running sums.
    void record_hair_depth(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t mode, float thin_px);
    void record_hair_opacity(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, float thin_px);
    void record_composite(VkCommandBuffer cmd, uint32_t mode);

    vk::Buffer mesh_depth, hair_depth, composite;
    vk::Buffer opacity;  // deep opacity maps: [light][texel] records (ff_shared.h FF_DOM_RECORD)
    uint32_t res = 0, hair_res = 0, lights = 0, dom_layers = 0;

private:
    // One dispatch per light of shadow_hair.comp in map_mode (FF_HAIR_MAP_*).
    void dispatch_hair(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t map_mode,
                       float thin_px);

    vk::Context* ctx_ = nullptr;
    vk::Image depth_image_;
    vk::Pipeline mesh_, hair_, composite_;
};

}  // namespace ff
