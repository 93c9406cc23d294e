#include "render/surface_pass.h"

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<SurfacePass> SurfacePass::create(vk::Context& ctx, bool ray_query) {
    SurfacePass p;
    p.ray_query = ray_query;
    FF_TRY(pipe, vk::Pipeline::compute(ctx, ray_query ? shaders::surface_rq : shaders::surface_bvh));
    p.pipeline_ = std::move(pipe);
    return p;
}

void SurfacePass::record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const vk::Buffer& shadow,
                         const vk::Buffer& opacity, const vk::Buffer& color, const vk::Buffer& depth, uint32_t width,
                         uint32_t height) {
    using vk::at;
    std::vector<vk::Binding> common = {at(FF_B_FRAME, &frame), at(FF_B_SURFACE_TRI_POS, &scene.tri_pos),
                         at(FF_B_SURFACE_TRI_NRM, &scene.tri_nrm), at(FF_B_SURFACE_MATERIALS, &scene.mesh_materials),
                         at(FF_B_SURFACE_NODES, &scene.bvh_nodes), at(FF_B_SURFACE_PRIMS, &scene.bvh_prims),
                         at(FF_B_SURFACE_SHADOW, &shadow), at(FF_B_SURFACE_OUT_COLOR, &color),
                         at(FF_B_SURFACE_OUT_DEPTH, &depth), at(FF_B_SURFACE_OPACITY, &opacity)};
    if (ray_query) {
        FF_CHECK(scene.has_tlas);
        common.push_back(at(FF_B_SURFACE_TLAS, scene.tlas.handle));
        pipeline_.bind(cmd, common);
    } else {
        pipeline_.bind(cmd, common);
    }
    vkCmdDispatch(cmd, (width + FF_TILE_X - 1) / FF_TILE_X, (height + FF_TILE_Y - 1) / FF_TILE_Y, 1);
    vk::barrier(cmd);  // strands depth-test against, and the resolve blends over, this layer
}

}  // namespace ff
