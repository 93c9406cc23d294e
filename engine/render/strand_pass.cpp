#include "render/strand_pass.h"

#include <algorithm>

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<StrandPass> StrandPass::create(vk::Context& ctx, uint32_t width, uint32_t height, uint64_t budget_bytes,
                                      uint32_t max_bands, bool lists) {
    StrandPass p;
    FF_TRY(shade, vk::Pipeline::compute(ctx, shaders::hair_shade));
    p.shade_ = std::move(shade);
    if (!lists) return p;  // shading only: the tiled visibility (tile_pass.h) draws the strands
    p.width = width;
    p.height = height;
    p.max_bands = max_bands;
    uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    uint64_t pool = std::min<uint64_t>(budget_bytes, range) / sizeof(gpu::GpuFragment) * sizeof(gpu::GpuFragment);
    FF_CHECK_MSG(pool >= sizeof(gpu::GpuFragment) * 1024, "validate() keeps the fragment budget >= 32 KiB");
    p.capacity = uint32_t(std::min<uint64_t>(pool / sizeof(gpu::GpuFragment), 0xfffffff0u));
    uint64_t head_bytes = uint64_t(width) * height * sizeof(uint32_t);
    FF_CHECK_MSG(head_bytes <= range, "check_image_size() keeps 16 bytes per pixel within one buffer");
    FF_TRY(h, vk::Buffer::create(ctx, head_bytes, 0, vk::Memory::gpu, "fragment list heads"));
    FF_TRY(n, vk::Buffer::create(ctx, pool, 0, vk::Memory::gpu, "fragment node pool"));
    FF_TRY(s, vk::Buffer::create(ctx, uint64_t(max_bands) * FF_STAT_COUNT * sizeof(uint32_t), 0, vk::Memory::host,
                                 "fragment statistics"));
    p.heads = std::move(h);
    p.nodes = std::move(n);
    p.stats = std::move(s);
    FF_TRY(pipe, vk::Pipeline::compute(ctx, shaders::strand));
    p.pipeline_ = std::move(pipe);
    return p;
}

Result<void> StrandPass::reserve_points(vk::Context& ctx, uint32_t points, uint32_t strands, uint32_t lights) {
    const VkDeviceSize range = ctx.properties.limits.maxStorageBufferRange;
    VkDeviceSize tip_bytes = (VkDeviceSize(FF_TIPS_LIST) + strands) * 4;
    if (tips.size < tip_bytes) {
        if (tip_bytes > range)
            return fail("hair: " + std::to_string(strands) + " strands need more shading memory than one storage buffer holds");
        FF_TRY(t, vk::Buffer::create(ctx, tip_bytes, 0, vk::Memory::gpu, "strand tip queue"));
        tips = std::move(t);
    }
    VkDeviceSize need = std::max<VkDeviceSize>(VkDeviceSize(points) * 16, 16);
    if (intensity.size < need) {
        if (need > range)
            return fail("hair: " + std::to_string(points) + " points need more shading memory than one storage buffer holds");
        FF_TRY(b, vk::Buffer::create(ctx, need, 0, vk::Memory::gpu, "strand intensities"));
        intensity = std::move(b);
    }
    // A tag and a lit fraction per light for every point. Where they exceed one storage buffer (8 lights on more
    // than 3.7M points on lavapipe) nothing is kept: each frame looks the shadows up again, as the first one does.
    const VkDeviceSize lit_bytes = VkDeviceSize(points) * (1 + lights) * 4;
    keeps_lit = points > 0 && lights > 0 && lit_bytes <= range;
    const VkDeviceSize lit_need = keeps_lit ? lit_bytes : 16;
    if (lit.size < lit_need) {
        FF_TRY(b, vk::Buffer::create(ctx, lit_need, 0, vk::Memory::gpu, "strand lit fractions"));
        lit = std::move(b);
        clear_lit_ = true;
    }
    return {};
}

void StrandPass::shadows_changed() {
    if (++lit_generation_ == FF_LIT_GENERATIONS) {
        lit_generation_ = 1;
        clear_lit_ = true;  // tags of the generation about to be reused
    }
}

void StrandPass::record_shading(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene,
                                const DrawList& list, const vk::Buffer& shadow, const vk::Buffer& opacity,
                                float thin_px, const vk::Buffer* tile_sets) {
    if (scene.segment_count == 0) return;
    FF_CHECK(intensity.size >= VkDeviceSize(scene.point_count) * 16);
    // A strand has one tip segment in any draw list: the queue holds every tip.
    const uint32_t tip_capacity = uint32_t(tips.size / 4 - FF_TIPS_LIST);
    FF_CHECK(tip_capacity >= scene.strand_count);
    static_assert(FF_TIPS_RELIT == FF_TIPS_COUNT + 1 && FF_TIPS_SHADED == FF_TIPS_COUNT + 2);
    vkCmdFillBuffer(cmd, tips.handle, FF_TIPS_COUNT * 4, 12, 0);  // the queue's count, the points relit and shaded
    FF_CHECK_MSG(lit_generation_ > 0, "shadows_changed() precedes the first shading");
    const uint32_t generation = keeps_lit ? lit_generation_ : 0;
    if (keeps_lit && clear_lit_) {
        vkCmdFillBuffer(cmd, lit.handle, 0, VkDeviceSize(scene.point_count) * 4, 0);  // tag 0: no generation
        clear_lit_ = false;
    }
    vk::barrier(cmd);
    using vk::at;
    shade_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_SHADE_POINTS, &scene.points), at(FF_B_SHADE_COLORS, &scene.colors),
                      at(FF_B_SHADE_SEGMENTS, &list.segments), at(FF_B_SHADE_STRAND_MAT, &scene.strand_material),
                      at(FF_B_SHADE_MATERIALS, &scene.hair_materials), at(FF_B_SHADE_SHADOW, &shadow),
                      at(FF_B_SHADE_OPACITY, &opacity), at(FF_B_SHADE_INTENSITY, &intensity),
                      at(FF_B_SHADE_TIPS, &tips), at(FF_B_SHADE_LIT, &lit),
                      at(FF_B_SHADE_TILE_SETS, tile_sets ? tile_sets : &tips)});  // (unread without tile sets)
    const uint32_t binned_only = tile_sets ? 1u : 0u;
    shade_.push(cmd, gpu::GpuShadePush{scene.segment_count, FF_SHADE_FIRST_POINTS, tip_capacity, scene.point_count,
                                       generation, thin_px, binned_only});
    vkCmdDispatch(cmd, shaders::linear_groups(scene.segment_count), 1, 1);
    vk::barrier(cmd);  // the tips' run reads the queue
    shade_.push(cmd, gpu::GpuShadePush{scene.segment_count, FF_SHADE_TIPS, tip_capacity, scene.point_count, generation,
                                       thin_px, binned_only});
    vkCmdDispatch(cmd, shaders::linear_groups(scene.strand_count), 1, 1);
    vk::barrier(cmd);  // the strand pass reads the intensities
}

std::pair<uint32_t, uint32_t> StrandPass::shaded_points(vk::Context& ctx) const {
    if (tips.size == 0) return {0, 0};
    uint32_t n[2] = {0, 0};  // FF_TIPS_RELIT, FF_TIPS_SHADED
    vk::download(ctx, tips, n, 8, FF_TIPS_RELIT * 4);
    return {n[0], n[1]};
}

void StrandPass::record_band(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene,
                             const DrawList* list, const vk::Buffer& surface_depth, uint32_t y0, uint32_t y1,
                             uint32_t stats_slot, uint32_t method) {
    FF_CHECK(stats_slot < max_bands && y0 < y1 && y1 <= height);
    VkDeviceSize row = VkDeviceSize(width) * sizeof(uint32_t);
    vkCmdFillBuffer(cmd, heads.handle, y0 * row, (y1 - y0) * row, FF_NIL);
    vkCmdFillBuffer(cmd, stats.handle, VkDeviceSize(stats_slot) * FF_STAT_COUNT * 4, FF_STAT_COUNT * 4, 0);
    vk::barrier(cmd);  // cleared heads and counters before the appends
    if (list && list->capacity_segments > 0) {
        using vk::at;
        pipeline_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_STRAND_POINTS, &scene.points),
                             at(FF_B_STRAND_COLORS, &scene.colors), at(FF_B_STRAND_SEGMENTS, &list->segments),
                             at(FF_B_STRAND_INTENSITY, &intensity), at(FF_B_STRAND_SURF_DEPTH, &surface_depth),
                             at(FF_B_STRAND_HEADS, &heads), at(FF_B_STRAND_NODES, &nodes), at(FF_B_STRAND_STATS, &stats)});
        pipeline_.push(cmd, gpu::GpuStrandPush{list->capacity_segments, y0, y1, capacity, stats_slot * FF_STAT_COUNT, method});
        uint32_t groups = std::min<uint32_t>((list->capacity_segments + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 65535u);
        vkCmdDispatch(cmd, groups, 1, 1);
    }
    vk::barrier(cmd);  // the resolve reads the finished lists
}

}  // namespace ff
