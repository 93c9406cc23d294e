#include "render/raytrace_pass.h"

#include <algorithm>
#include <bit>
#include <chrono>

#include "accel/bvh.h"
#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<RaytracePass> RaytracePass::create(vk::Context& ctx, const GpuScene& scene, uint32_t width, uint32_t height) {
    RaytracePass p;
    p.width = width;
    p.height = height;
    // Primitives: the triangles as they are, then one "triangle" per segment whose bounding box is
    // the box of the segment's cone frustum (its larger end radius all along) (the builder only looks at primitive bounds and centroids).
    auto t0 = std::chrono::steady_clock::now();
    std::vector<glm::vec3> soup = scene.cpu_triangles;
    soup.reserve(soup.size() + scene.cpu_segments.size() * 3);
    for (const glm::uvec2& seg : scene.cpu_segments) {
        glm::vec4 a = scene.cpu_points[seg.x], b = scene.cpu_points[seg.x + 1];
        float r = 0.5f * std::max(a.w, b.w);
        glm::vec3 lo = glm::min(glm::vec3(a), glm::vec3(b)) - r, hi = glm::max(glm::vec3(a), glm::vec3(b)) + r;
        soup.push_back(lo);
        soup.push_back(hi);
        soup.push_back(0.5f * (lo + hi));
    }
    Bvh bvh = build_bvh(soup);
    p.bvh_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    FF_TRY(nodes, vk::upload_new(ctx, std::span<const gpu::GpuBvhNode>(bvh.nodes), 0, "reference BVH nodes"));
    FF_TRY(prims, vk::upload_new(ctx, std::span<const uint32_t>(bvh.prims), 0, "reference BVH primitives"));
    p.nodes_ = std::move(nodes);
    p.prims_ = std::move(prims);
    uint64_t px = uint64_t(width) * height;
    FF_TRY(acc, vk::Buffer::create(ctx, px * 16, 0, vk::Memory::gpu, "reference accumulation"));
    FF_TRY(dep, vk::Buffer::create(ctx, px * 4, 0, vk::Memory::gpu, "reference depth"));
    p.accum = std::move(acc);
    p.depth = std::move(dep);
    FF_TRY(pipe, vk::Pipeline::compute(ctx, shaders::raytrace));
    p.pipeline_ = std::move(pipe);
    return p;
}

uint32_t RaytracePass::batch_rows(uint32_t n) const {
    const uint64_t px = uint64_t(width) * height;
    return uint32_t(std::clamp<uint64_t>((1u << 20) / std::max<uint64_t>(px * n, 1), 1, n));
}

void RaytracePass::record_clear(VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, accum.handle, 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(cmd, depth.handle, 0, VK_WHOLE_SIZE, 0x7f800000u);  // +inf
    vk::barrier(cmd);  // cleared before accumulation
}

void RaytracePass::record_batch(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t n,
                                uint32_t row0, uint32_t rows) {
    using vk::at;
    pipeline_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_RT_TRI_POS, &scene.tri_pos), at(FF_B_RT_TRI_NRM, &scene.tri_nrm),
                         at(FF_B_RT_MATERIALS, &scene.mesh_materials), at(FF_B_RT_NODES, &nodes_),
                         at(FF_B_RT_PRIMS, &prims_), at(FF_B_RT_POINTS, &scene.points), at(FF_B_RT_COLORS, &scene.colors),
                         at(FF_B_RT_SEGMENTS, &scene.segments), at(FF_B_RT_STRAND_MAT, &scene.strand_material),
                         at(FF_B_RT_HAIR_MATERIALS, &scene.hair_materials), at(FF_B_RT_ACCUM, &accum),
                         at(FF_B_RT_DEPTH, &depth)});
    pipeline_.push(cmd, gpu::GpuRaytracePush{scene.triangle_count, n, row0, rows});
    vkCmdDispatch(cmd, (width + FF_TILE_X - 1) / FF_TILE_X, (height + FF_TILE_Y - 1) / FF_TILE_Y, 1);
    vk::barrier(cmd);  // the next batch accumulates onto this one; readback follows the last
}

}  // namespace ff
