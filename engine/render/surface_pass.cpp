#include "render/surface_pass.h"

#include "ff_shared.h"

namespace ff {

Result<SurfacePass> SurfacePass::create(vk::Context& ctx, bool ray_query) {
    SurfacePass p;
    p.ray_query = ray_query;
    std::vector<VkDescriptorType> types = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
    for (int i = 1; i <= 9; ++i) types.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    if (ray_query) types.push_back(VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR);
    FF_TRY(pipe, vk::Pipeline::compute(ctx, ray_query ? "surface_rq.comp" : "surface_bvh.comp", types));
    p.pipeline_ = std::move(pipe);
    return p;
}

void SurfacePass::record(VkCommandBuffer cmd, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene,
                         const ShadowPass& shadow, const vk::Buffer& color, const vk::Buffer& depth, uint32_t width,
                         uint32_t height) {
    timer.begin(cmd, "surface");
    if (ray_query) {
        FF_CHECK(scene.has_tlas);
        pipeline_.bind(cmd, {{&frame}, {&scene.tri_pos}, {&scene.tri_nrm}, {&scene.mesh_materials}, {&scene.bvh_nodes},
                             {&scene.bvh_prims}, {&shadow.composite}, {&color}, {&depth}, {&shadow.opacity},
                             {nullptr, scene.tlas.handle}});
    } else {
        pipeline_.bind(cmd, {{&frame}, {&scene.tri_pos}, {&scene.tri_nrm}, {&scene.mesh_materials}, {&scene.bvh_nodes},
                             {&scene.bvh_prims}, {&shadow.composite}, {&color}, {&depth}, {&shadow.opacity}});
    }
    vkCmdDispatch(cmd, (width + FF_TILE_X - 1) / FF_TILE_X, (height + FF_TILE_Y - 1) / FF_TILE_Y, 1);
    vk::barrier(cmd);  // strands depth-test against, and the resolve blends over, this layer
    timer.end(cmd);
}

}  // namespace ff
