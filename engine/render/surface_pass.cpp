#include "render/surface_pass.h"

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<SurfacePass> SurfacePass::create(vk::Context& ctx, bool ray_query, uint32_t width, uint32_t height) {
    SurfacePass p;
    p.ray_query = ray_query;
    FF_TRY(pipe, vk::Pipeline::compute(ctx, ray_query ? shaders::surface_rq : shaders::surface_bvh));
    p.pipeline_ = std::move(pipe);
    FF_TRY(edges, vk::Pipeline::compute(ctx, shaders::surface_edges));
    p.edges_ = std::move(edges);
    // One slot per pixel (check_image_size keeps 16 bytes per pixel within one buffer, so 4 fit).
    FF_TRY(list, vk::Buffer::create(ctx, (FF_EDGES_LIST + uint64_t(width) * height) * 4,
                                    VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, vk::Memory::gpu, "surface edge pixels"));
    p.list_ = std::move(list);
    FF_TRY(counted, vk::Buffer::create(ctx, 4, 0, vk::Memory::host, "surface edge count"));
    p.counted_ = std::move(counted);
    return p;
}

void SurfacePass::record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const vk::Buffer& shadow,
                         const vk::Buffer& opacity, const vk::Buffer& color, const vk::Buffer& depth, uint32_t width,
                         uint32_t height, uint32_t spp, SurfaceAa aa) {
    FF_CHECK(list_.size >= (FF_EDGES_LIST + uint64_t(width) * height) * 4);
    using vk::at;
    std::vector<vk::Binding> common = {at(FF_B_FRAME, &frame), at(FF_B_SURFACE_TRI_POS, &scene.tri_pos),
                         at(FF_B_SURFACE_TRI_NRM, &scene.tri_nrm), at(FF_B_SURFACE_MATERIALS, &scene.mesh_materials),
                         at(FF_B_SURFACE_NODES, &scene.bvh_nodes), at(FF_B_SURFACE_PRIMS, &scene.bvh_prims),
                         at(FF_B_SURFACE_SHADOW, &shadow), at(FF_B_SURFACE_OUT_COLOR, &color),
                         at(FF_B_SURFACE_OUT_DEPTH, &depth), at(FF_B_SURFACE_OPACITY, &opacity),
                         at(FF_B_SURFACE_EDGES, &list_)};
    if (ray_query) {
        FF_CHECK(scene.has_tlas);
        common.push_back(at(FF_B_SURFACE_TLAS, scene.tlas.handle));
    }
    const bool listed = spp > 1 && aa == SurfaceAa::edges;
    last_listed_ = listed;
    last_refined_ = spp > 1 && !listed ? uint64_t(width) * height : 0;
    pipeline_.bind(cmd, common);
    pipeline_.push(cmd, gpu::GpuSurfacePush{FF_SURFACE_EVERY_PIXEL, listed ? 1u : spp});
    const uint32_t gx = (width + FF_TILE_X - 1) / FF_TILE_X, gy = (height + FF_TILE_Y - 1) / FF_TILE_Y;
    vkCmdDispatch(cmd, gx, gy, 1);
    vk::barrier(cmd);  // strands depth-test against, and the resolve blends over, this layer
    if (!listed) return;
    // The edges of the one-sample image, then those pixels supersampled.
    vkCmdFillBuffer(cmd, list_.handle, 0, 4, 0);  // dispatch arguments (0, 1, 1), count 0
    vkCmdFillBuffer(cmd, list_.handle, 4, 8, 1);
    vkCmdFillBuffer(cmd, list_.handle, FF_EDGES_COUNT * 4, 4, 0);
    vk::barrier(cmd);
    edges_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_EDGES_COLOR, &color), at(FF_B_EDGES_DEPTH, &depth),
                      at(FF_B_EDGES_LIST, &list_)});
    vkCmdDispatch(cmd, gx, gy, 1);
    vk::barrier(cmd);  // the list and its dispatch arguments
    pipeline_.bind(cmd, common);
    pipeline_.push(cmd, gpu::GpuSurfacePush{FF_SURFACE_LISTED, spp});
    vkCmdDispatchIndirect(cmd, list_.handle, 0);
    VkBufferCopy copy{FF_EDGES_COUNT * 4, 0, 4};
    vkCmdCopyBuffer(cmd, list_.handle, counted_.handle, 1, &copy);
    vk::barrier(cmd);
}

uint64_t SurfacePass::refined_pixels() const {
    if (!last_listed_) return last_refined_;
    return *static_cast<const uint32_t*>(counted_.mapped);
}

}  // namespace ff
