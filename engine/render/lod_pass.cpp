#include "render/lod_pass.h"

#include <algorithm>

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<LodPass> LodPass::create(vk::Context& ctx, const GpuScene& scene) {
    LodPass p;
    VkDeviceSize seg_bytes = std::max<VkDeviceSize>(VkDeviceSize(scene.segment_count) * sizeof(gpu::GpuDrawSegment), 16);
    if (seg_bytes > ctx.properties.limits.maxStorageBufferRange)
        return fail("lod: " + std::to_string(scene.segment_count) +
                    " segments exceed one storage buffer's draw list; render with --lod off");
    FF_TRY(segs, vk::Buffer::create(ctx, seg_bytes, 0, vk::Memory::gpu, "LOD draw segments"));
    FF_TRY(strands, vk::Buffer::create(ctx, std::max<VkDeviceSize>(VkDeviceSize(scene.drawn_strand_count) * 8, 16), 0,
                                       vk::Memory::gpu, "LOD draw strands"));
    FF_TRY(counts, vk::Buffer::create(ctx, FF_LOD_COUNT * sizeof(uint32_t), 0, vk::Memory::host, "LOD counts"));
    p.list_.segments = std::move(segs);
    p.list_.strands = std::move(strands);
    p.list_.counts = std::move(counts);
    p.list_.capacity_segments = scene.segment_count;
    p.list_.capacity_strands = scene.drawn_strand_count;
    FF_TRY(pipe, vk::Pipeline::compute(ctx, shaders::lod));
    p.pipeline_ = std::move(pipe);
    return p;
}

void LodPass::record(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, float lod_px) {
    DrawList& l = list_;
    vkCmdFillBuffer(cmd, l.counts.handle, 0, VK_WHOLE_SIZE, 0);
    vk::barrier(cmd);  // counters cleared before the appends
    if (scene.drawn_strand_count > 0) {
        using vk::at;
        pipeline_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_LOD_POINTS, &scene.points),
                             at(FF_B_LOD_STRAND_SEGS, &scene.full.strands), at(FF_B_LOD_SEGMENTS, &scene.segments),
                             at(FF_B_LOD_DRAW, &l.segments), at(FF_B_LOD_DRAW_STRANDS, &l.strands),
                             at(FF_B_LOD_COUNTERS, &l.counts)});
        pipeline_.push(cmd, gpu::GpuLodPush{scene.drawn_strand_count, lod_px});
        vkCmdDispatch(cmd, std::min<uint32_t>((scene.drawn_strand_count + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 65535u),
                      1, 1);
    }
    vk::barrier(cmd);  // the shadow and strand passes read the list
}

LodCounts LodPass::counts() const {
    const auto* c = static_cast<const uint32_t*>(list_.counts.mapped);
    LodCounts r;
    r.segments = c[FF_LOD_SEGMENTS];
    r.strands = c[FF_LOD_STRANDS];
    r.culled = c[FF_LOD_CULLED];
    r.thinned = c[FF_LOD_THINNED];
    r.simplified = c[FF_LOD_SIMPLIFIED];
    return r;
}

}  // namespace ff
