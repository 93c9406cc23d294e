#include "render/resolve_pass.h"

#include "ff_shared.h"

namespace ff {

Result<ResolvePass> ResolvePass::create(vk::Context& ctx, uint32_t max_per_pixel) {
    ResolvePass p;
    std::vector<VkDescriptorType> types = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
    for (int i = 1; i <= 7; ++i) types.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    FF_TRY(pipe, vk::Pipeline::compute(ctx, "resolve.comp", types, 5 * sizeof(uint32_t), {max_per_pixel}));
    p.pipeline_ = std::move(pipe);
    return p;
}

void ResolvePass::record_band(VkCommandBuffer cmd, const vk::Buffer& frame, const vk::Buffer& surface_color,
                              const vk::Buffer& surface_depth, const StrandPass& strands, const vk::Buffer& out_color,
                              const vk::Buffer& out_depth, uint32_t y0, uint32_t y1, uint32_t stats_slot,
                              uint32_t method) {
    pipeline_.bind(cmd, {{&frame}, {&surface_color}, {&surface_depth}, {&strands.heads}, {&strands.nodes}, {&out_color},
                         {&out_depth}, {&strands.stats}});
    uint32_t push[5] = {y0, y1, strands.capacity, stats_slot * FF_STAT_COUNT, method};
    pipeline_.push(cmd, push, sizeof(push));
    vkCmdDispatch(cmd, (strands.width + FF_TILE_X - 1) / FF_TILE_X, (y1 - y0 + FF_TILE_Y - 1) / FF_TILE_Y, 1);
    vk::barrier(cmd);  // the next band reuses the node pool; readback follows the last band
}

}  // namespace ff
