#include "render/tile_pass.h"

#include <algorithm>

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

void TilePass::bind_bin(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList& list,
                        const vk::Buffer& cursor_or_counts) {
    // The count walk adds to the counts, the write walk takes slots from the cursors: the same binding.
    using vk::at;
    bin_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_BINNING_POINTS, &scene.points),
                    at(FF_B_BINNING_SEGMENTS, &list.segments), at(FF_B_BINNING_CURSOR, &cursor_or_counts),
                    at(FF_B_BINNING_ENTRIES, &entries), at(FF_B_BINNING_STATS, &stats),
                    at(FF_B_BINNING_TILE_SETS, &tile_sets), at(FF_B_BINNING_TILE_FAR, &tile_far)});
}

Result<TilePass> TilePass::create(vk::Context& ctx, uint32_t width, uint32_t height, uint64_t budget_bytes,
                                  uint32_t segments) {
    TilePass p;
    p.width = width;
    p.height = height;
    p.tiles_x = (width + FF_STRAND_TILE - 1) / FF_STRAND_TILE;
    p.tiles_y = (height + FF_STRAND_TILE - 1) / FF_STRAND_TILE;
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    p.budget_entries = std::min<uint64_t>(budget_bytes, range) / sizeof(glm::uvec2);
    p.budget_entries = std::min<uint64_t>(p.budget_entries, 0xfffffff0u);
    FF_CHECK_MSG(p.budget_entries >= 4096, "validate() keeps the fragment budget >= 32 KiB");
    const uint64_t tiles = uint64_t(p.tiles_x) * p.tiles_y;
    FF_TRY(c, vk::Buffer::create(ctx, tiles * 4, 0, vk::Memory::gpu, "tile entry counts"));
    FF_TRY(o, vk::Buffer::create(ctx, tiles * 4, 0, vk::Memory::gpu, "tile entry offsets"));
    FF_TRY(u, vk::Buffer::create(ctx, tiles * 4, 0, vk::Memory::gpu, "tile entry cursors"));
    FF_TRY(far, vk::Buffer::create(ctx, tiles * 4, 0, vk::Memory::gpu, "tile hairless depths"));
    p.tile_far = std::move(far);
    FF_TRY(r, vk::Buffer::create(ctx, uint64_t(p.tiles_y) * 4, 0, vk::Memory::host, "tile row totals"));
    FF_TRY(e, vk::Buffer::create(ctx, 4096 * sizeof(glm::uvec2), 0, vk::Memory::gpu, "tile entries"));
    FF_TRY(s, vk::Buffer::create(ctx, FF_STAT_COUNT * 4, 0, vk::Memory::host, "tile statistics"));
    const uint64_t set_bytes = std::max<uint64_t>(segments, 1) * 4;
    if (set_bytes > range)
        return fail("tiled visibility: " + std::to_string(segments) + " draw-list segments need " +
                    std::to_string(set_bytes >> 20) + " MiB of tile sets, over the device's storage-buffer limit of " +
                    std::to_string(range >> 20) + " MiB");
    FF_TRY(sets, vk::Buffer::create(ctx, set_bytes, 0, vk::Memory::gpu, "segment tile sets"));
    p.tile_sets = std::move(sets);
    // One list slot per tile: a tile is listed at most once per band.
    FF_TRY(redo, vk::Buffer::create(ctx, (FF_REDO_LIST + tiles) * 4, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, vk::Memory::gpu,
                                    "tiles to redo"));
    p.redo = std::move(redo);
    p.counts = std::move(c);
    p.offsets = std::move(o);
    p.cursor = std::move(u);
    p.row_ends = std::move(r);
    p.entries = std::move(e);
    p.stats = std::move(s);
    FF_TRY(bin, vk::Pipeline::compute(ctx, shaders::strand_bin));
    FF_TRY(sort, vk::Pipeline::compute(ctx, shaders::strand_sort, {FF_LINEAR_GROUP}));
    FF_TRY(sort_redo, vk::Pipeline::compute(ctx, shaders::strand_sort, {1u}));  // one listed tile per group
    p.sort_redo_ = std::move(sort_redo);
    p.sort_ = std::move(sort);
    FF_TRY(depth, vk::Pipeline::compute(ctx, shaders::tile_depth));
    p.depth_ = std::move(depth);
    FF_TRY(scan, vk::Pipeline::compute(ctx, shaders::strand_scan));
    FF_TRY(tile, vk::Pipeline::compute(ctx, shaders::strand_tile));
    p.bin_ = std::move(bin);
    p.scan_ = std::move(scan);
    p.tile_ = std::move(tile);
    return p;
}

uint64_t TilePass::bytes() const {
    return counts.size + offsets.size + cursor.size + row_ends.size + entries.size + stats.size + redo.size +
           tile_sets.size + tile_far.size;
}

gpu::GpuTilePush TilePass::push_for(const DrawList* list, uint32_t method) const {
    gpu::GpuTilePush push{};
    push.segment_count = list ? list->capacity_segments : 0;
    push.tiles_x = tiles_x;
    push.tiles_y = tiles_y;
    push.row1 = tiles_y;
    push.capacity = uint32_t(entries.size / sizeof(glm::uvec2));
    push.method = method;
    return push;
}

using shaders::linear_groups;

void TilePass::record_count(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                            const vk::Buffer& surface_depth, uint32_t method) {
    vkCmdFillBuffer(cmd, counts.handle, 0, counts.size, 0);
    vkCmdFillBuffer(cmd, stats.handle, 0, stats.size, 0);
    gpu::GpuTilePush push = push_for(list, method);
    vk::barrier(cmd);
    push.mode = FF_BIN_COUNT;
    if (list && list->capacity_segments > 0) {
        using vk::at;
        depth_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_TILE_DEPTH_SURF_DEPTH, &surface_depth),
                          at(FF_B_TILE_DEPTH_FAR, &tile_far)});
        depth_.push(cmd, push);
        vkCmdDispatch(cmd, linear_groups(tiles_x * tiles_y), 1, 1);
        vk::barrier(cmd);  // the count and write walks read the tiles' depths
        bind_bin(cmd, frame, scene, *list, counts);
        bin_.push(cmd, push);
        vkCmdDispatch(cmd, linear_groups(list->capacity_segments), 1, 1);
        vk::barrier(cmd);
    }
    using vk::at;
    scan_.bind(cmd, {at(FF_B_SCAN_COUNTS, &counts), at(FF_B_SCAN_OFFSETS, &offsets), at(FF_B_SCAN_CURSOR, &cursor),
                     at(FF_B_SCAN_ROW_ENDS, &row_ends), at(FF_B_SCAN_STATS, &stats)});
    scan_.push(cmd, push);
    vkCmdDispatch(cmd, 1, 1, 1);
    vk::barrier(cmd);
}

Result<std::vector<TileBand>> TilePass::plan(vk::Context& ctx) {
    const auto* ends = static_cast<const uint32_t*>(row_ends.mapped);
    const uint64_t total = tiles_y ? ends[tiles_y - 1] : 0;
    // The entry buffer holds the whole frame when the budget allows (one band), else the budget.
    uint64_t want = std::min<uint64_t>(std::max<uint64_t>(total, 4096), budget_entries);
    if (entries.size / sizeof(glm::uvec2) < want) {
        // Some headroom, so that a frame a little denser than the last does not reallocate.
        uint64_t grow = std::min<uint64_t>(want + want / 4, budget_entries);
        entries = vk::Buffer{};
        FF_TRY(e, vk::Buffer::create(ctx, grow * sizeof(glm::uvec2), 0, vk::Memory::gpu, "tile entries"));
        entries = std::move(e);
    }
    const uint64_t capacity = entries.size / sizeof(glm::uvec2);
    std::vector<TileBand> bands;
    uint32_t row = 0;
    uint64_t base = 0;
    while (row < tiles_y) {
        TileBand b;
        b.row0 = row;
        b.base = uint32_t(base);
        // At least one row; then as many as fit.
        ++row;
        while (row < tiles_y && ends[row] - base <= capacity) ++row;
        b.row1 = row;
        base = ends[row - 1];
        bands.push_back(b);
    }
    return bands;
}

gpu::GpuTilePush TilePass::band_push(const DrawList* list, const TileBand& band, uint32_t method) const {
    gpu::GpuTilePush push = push_for(list, method);
    push.row0 = band.row0;
    push.row1 = band.row1;
    push.base = band.base;
    push.mode = FF_BIN_WRITE;
    return push;
}

void TilePass::record_bin(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                          const TileBand& band, uint32_t method) {
    // The band's redo list starts empty: dispatch arguments (0, 1, 1), count 0.
    vkCmdFillBuffer(cmd, redo.handle, 0, 4, 0);
    vkCmdFillBuffer(cmd, redo.handle, 4, 8, 1);
    vkCmdFillBuffer(cmd, redo.handle, 12, 4, 0);
    vk::barrier(cmd);
    if (!list || list->capacity_segments == 0) return;
    bind_bin(cmd, frame, scene, *list, cursor);
    bin_.push(cmd, band_push(list, band, method));
    vkCmdDispatch(cmd, linear_groups(list->capacity_segments), 1, 1);
    vk::barrier(cmd);
}

void TilePass::record_sort(VkCommandBuffer cmd, const DrawList* list, const TileBand& band, uint32_t method,
                           uint32_t run, uint32_t prefix) {
    const vk::Pipeline& pipe = run == FF_TILES_REDO ? sort_redo_ : sort_;
    pipe.bind(cmd, {vk::at(FF_B_SORT_COUNTS, &counts), vk::at(FF_B_SORT_OFFSETS, &offsets),
                    vk::at(FF_B_SORT_ENTRIES, &entries), vk::at(FF_B_SORT_REDO, &redo)});
    gpu::GpuTilePush push = band_push(list, band, method);
    push.mode = run;
    push.prefix = prefix;
    pipe.push(cmd, push);
    if (run == FF_TILES_REDO)
        vkCmdDispatchIndirect(cmd, redo.handle, 0);  // one group per listed tile
    else
        vkCmdDispatch(cmd, linear_groups((band.row1 - band.row0) * tiles_x), 1, 1);
    vk::barrier(cmd);
}

void TilePass::record_resolve(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene,
                              const DrawList* list, const vk::Buffer& intensity, const vk::Buffer& surface_color,
                              const vk::Buffer& surface_depth, const vk::Buffer& out_color,
                              const vk::Buffer& out_depth, const TileBand& band, uint32_t method,
                              uint32_t visibility, uint32_t max_per_pixel, uint32_t run, uint32_t prefix) {
    gpu::GpuTilePush push = band_push(list, band, method);
    push.visibility = visibility;
    push.max_per_pixel = max_per_pixel;
    push.mode = run;
    push.prefix = prefix;
    // Without hair the segments and intensities are never read; any buffer binds.
    const vk::Buffer& seg = list ? list->segments : scene.points;
    using vk::at;
    tile_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_TILE_POINTS, &scene.points),
                     at(FF_B_TILE_SEGMENTS, &seg), at(FF_B_TILE_INTENSITY, &intensity),
                     at(FF_B_TILE_SURF_COLOR, &surface_color), at(FF_B_TILE_SURF_DEPTH, &surface_depth),
                     at(FF_B_TILE_COUNTS, &counts), at(FF_B_TILE_OFFSETS, &offsets), at(FF_B_TILE_ENTRIES, &entries),
                     at(FF_B_TILE_OUT_COLOR, &out_color), at(FF_B_TILE_OUT_DEPTH, &out_depth),
                     at(FF_B_TILE_STATS, &stats), at(FF_B_TILE_REDO, &redo)});
    tile_.push(cmd, push);
    if (run == FF_TILES_REDO)
        vkCmdDispatchIndirect(cmd, redo.handle, 0);  // one workgroup per listed tile
    else
        vkCmdDispatch(cmd, tiles_x, band.row1 - band.row0, 1);
    vk::barrier(cmd);
}

}  // namespace ff
