// Tiled strand visibility (README "Strand visibility"): the screen in FF_STRAND_TILE-pixel tiles,
// segments binned into the tiles they reach, each tile resolved front to back in workgroup memory
// with sub-pixel coverage masks (the A-buffer) or independent coverage (Eq. 13.5).
//   count:  strand_bin.comp (FF_BIN_COUNT) -> per-tile counts, per-segment tile sets; strand_scan.comp -> offsets,
//           row totals
//   plan:   (host) the tile rows cut into bands whose entries fit the entry buffer
//   bands:  strand_bin.comp (FF_BIN_WRITE) for the band's rows -> strand_sort.comp (each tile's entries
//           front to back) -> strand_tile.comp for the band's tiles
// Memory is what the frame needs: the entry buffer grows to the largest band, up to the budget. A frame
// whose entries exceed it runs in several bands (each re-walks the segments to bin its rows); only a
// single tile row with more entries than the whole buffer drops entries, and those are counted.
#pragma once

#include "render/gpu_scene.h"
#include "render/settings.h"
#include "ff_shared.h"

namespace ff {

struct TileBand {
    uint32_t row0 = 0, row1 = 0;  // tile rows
    uint32_t base = 0;            // index of the band's first entry in the frame's order
};

class TilePass {
public:
    // segments: the most draw-list slots a frame binds (each leaves its tiles to the write walk in tile_sets).
    static Result<TilePass> create(vk::Context& ctx, uint32_t width, uint32_t height, uint64_t budget_bytes,
                                   uint32_t segments);

    // Clears the counters, takes each tile's farthest hairless depth and counts every tile's entries (list
    // nullptr: no hair, every tile empty).
    void record_count(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                      const vk::Buffer& surface_depth, uint32_t method);
    // After record_count's submission: bands whose entries fit, growing the entry buffer as needed.
    Result<std::vector<TileBand>> plan(vk::Context& ctx);
    // Per band: bins the band's rows (a no-op without hair), sorts each of its tiles front to back
    // (for the methods that need_sort), and resolves its tiles into out_color / out_depth.
    void record_bin(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                    const TileBand& band, uint32_t method);
    static bool needs_sort(uint32_t method) { return method == FF_HAIR_BLEND || method == FF_HAIR_UNSORTED; }
    // run: FF_TILES_FIRST (every tile of the band; the sort orders each tile's front `prefix` entries, 0: all)
    // or FF_TILES_REDO (the tiles the first resolve listed: their sort finished, then resolved again).
    void record_sort(VkCommandBuffer cmd, const DrawList* list, const TileBand& band, uint32_t method, uint32_t run,
                     uint32_t prefix);
    void record_resolve(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                        const vk::Buffer& intensity, const vk::Buffer& surface_color, const vk::Buffer& surface_depth,
                        const vk::Buffer& out_color, const vk::Buffer& out_depth, const TileBand& band,
                        uint32_t method, uint32_t visibility, uint32_t max_per_pixel, uint32_t run, uint32_t prefix);

    const uint32_t* counters() const { return static_cast<const uint32_t*>(stats.mapped); }  // FF_STAT_*
    uint64_t bytes() const;  // device memory of the tiled visibility now

    uint32_t width = 0, height = 0, tiles_x = 0, tiles_y = 0;
    uint64_t budget_entries = 0;  // the most entries the budget allows
    vk::Buffer counts, offsets, cursor, row_ends, entries, stats;
    vk::Buffer tile_sets;  // per draw-list slot, the count walk's tiles (ff_shared.h FF_TILE_SET_*)
    vk::Buffer tile_far;   // per tile, the farthest hairless depth of its pixels (tile_depth.comp)
    vk::Buffer redo;  // the tiles to resolve again (ff_shared.h FF_TILES_*): dispatch arguments, then the list

private:
    void bind_bin(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList& list,
                  const vk::Buffer& cursor_or_counts);
    gpu::GpuTilePush push_for(const DrawList* list, uint32_t method) const;
    gpu::GpuTilePush band_push(const DrawList* list, const TileBand& band, uint32_t method) const;
    vk::Pipeline depth_, bin_, scan_, tile_, sort_, sort_redo_;
};

}  // namespace ff
