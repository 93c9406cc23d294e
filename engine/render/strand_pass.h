// Strand pass (seed 13.3.3.2): segments -> per-pixel fragment lists in a bounded node pool.
// The pool is sized from the fragment budget and the device's storage-buffer limit. When a frame's
// fragments do not fit, the frame is split into horizontal bands, each built and resolved on its
// own (the renderer re-runs the pass with more bands); only a single row that overflows the pool
// on its own drops fragments, and those are counted.
#pragma once

#include <utility>

#include "render/gpu_scene.h"
#include "render/settings.h"

namespace ff {

class StrandPass {
public:
    // lists: make the per-pixel lists (false: only the shading, for the tiled visibility).
    static Result<StrandPass> create(vk::Context& ctx, uint32_t width, uint32_t height, uint64_t budget_bytes,
                                     uint32_t max_bands, bool lists = true);
    // Clears the band's list heads and counters and builds its lists. stats_slot selects this band's
    // FF_STAT_COUNT counters in `stats`.
    // list: the camera's draw list; nullptr draws no hair (the band is still cleared).
    void record_band(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList* list,
                     const vk::Buffer& surface_depth, uint32_t y0, uint32_t y1, uint32_t stats_slot,
                     uint32_t method);  // FF_HAIR_*

    // Makes room for the per-point intensities of a scene with this many points, and for their lit fractions
    // under `lights` lights where those fit one storage buffer (else every frame looks them up again).
    Result<void> reserve_points(vk::Context& ctx, uint32_t points, uint32_t strands, uint32_t lights);
    // The shadow buffers are made again: the lit fractions kept are stale from the next shading on.
    void shadows_changed();
    // Shades the points of the camera's draw list once (hair_shade.comp); before the bands.
    // shadow, opacity: the composite shadow buffers and deep opacity maps (ShadowPass's).
    // thin_px: the deep opacity walks' thinning (ShadowPass::record_hair_depth), which a point's own strand follows.
    // tile_sets: the tiles' count walk of this list (TilePass::tile_sets, recorded before): only the points of
    // segments with tile entries are shaded. nullptr (the per-pixel lists): every point.
    void record_shading(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, const DrawList& list,
                        const vk::Buffer& shadow, const vk::Buffer& opacity, float thin_px,
                        const vk::Buffer* tile_sets);
    // After a frame: the points whose lit fractions its shading looked up rather than kept, and the points it shaded
    // (FrameStats::points_relit, points_shaded).
    std::pair<uint32_t, uint32_t> shaded_points(vk::Context& ctx) const;

    vk::Buffer heads, nodes, stats;  // stats: host-visible, FF_STAT_COUNT uints per band
    vk::Buffer intensity;            // per point: Eq. 13.3 intensity (rgb)
    vk::Buffer tips;                 // the shading's tip queue (ff_shared.h FF_TIPS_*), a slot per strand
    vk::Buffer lit;                  // the lit fractions kept between frames (ff_shared.h FF_LIT_*)
    bool keeps_lit = false;          // whether `lit` holds them (false: too large for one storage buffer)
    uint32_t capacity = 0;           // nodes
    uint32_t width = 0, height = 0, max_bands = 0;

private:
    vk::Pipeline pipeline_, shade_;
    uint32_t lit_generation_ = 0;  // the shadow buffers' generation (FF_LIT_TAG); 0 before the first frame
    bool clear_lit_ = true;        // the tags are cleared before the next shading (new buffer, or wrapped)
};

}  // namespace ff
