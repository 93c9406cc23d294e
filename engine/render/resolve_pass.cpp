#include "render/resolve_pass.h"

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<ResolvePass> ResolvePass::create(vk::Context& ctx, uint32_t max_per_pixel) {
    ResolvePass p;
    FF_TRY(pipe, vk::Pipeline::compute(ctx, shaders::resolve, {max_per_pixel}));
    p.pipeline_ = std::move(pipe);
    return p;
}

void ResolvePass::record_band(VkCommandBuffer cmd, const vk::Buffer& frame, const vk::Buffer& surface_color,
                              const vk::Buffer& surface_depth, const Lists& strands, const vk::Buffer& out_color,
                              const vk::Buffer& out_depth, uint32_t y0, uint32_t y1, uint32_t stats_slot,
                              uint32_t method) {
    using vk::at;
    pipeline_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_RESOLVE_SURF_COLOR, &surface_color),
                         at(FF_B_RESOLVE_SURF_DEPTH, &surface_depth), at(FF_B_RESOLVE_HEADS, &strands.heads),
                         at(FF_B_RESOLVE_NODES, &strands.nodes), at(FF_B_RESOLVE_OUT_COLOR, &out_color),
                         at(FF_B_RESOLVE_OUT_DEPTH, &out_depth), at(FF_B_RESOLVE_STATS, &strands.stats)});
    pipeline_.push(cmd, gpu::GpuResolvePush{y0, y1, strands.capacity, stats_slot * FF_STAT_COUNT, method});
    vkCmdDispatch(cmd, (strands.width + FF_TILE_X - 1) / FF_TILE_X, (y1 - y0 + FF_TILE_Y - 1) / FF_TILE_Y, 1);
    vk::barrier(cmd);  // the next band reuses the node pool; readback follows the last band
}

}  // namespace ff
