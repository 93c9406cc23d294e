// Reference pass (seed 13.2, brute force): meshes and strands (as cylinders) ray traced together
// with stratified supersampling and exact ray-traced shadows (shaders/raytrace.comp). Used as the
// ground truth of the benchmarks and, at low sample counts, as the brute-force competitor.
#pragma once

#include "render/gpu_scene.h"

namespace ff {

class RaytracePass {
public:
    // Builds one BVH over the scene's triangles and segment boxes (binned SAH, like the meshes').
    static Result<RaytracePass> create(vk::Context& ctx, const GpuScene& scene, uint32_t width, uint32_t height);
    // spp = n * n samples per pixel are taken in batches of sample rows, each its own submission, so that
    // progress can be reported between them: about 1M primary samples per batch.
    uint32_t batch_rows(uint32_t n) const;
    void record_clear(VkCommandBuffer cmd);  // before the first batch
    // Adds sample rows [row0, row0 + rows) of the n x n per pixel to the accumulation buffers.
    void record_batch(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t n, uint32_t row0,
                      uint32_t rows);

    vk::Buffer accum, depth;  // vec4 (sum of premultiplied colour, hits) and nearest distance per pixel
    uint32_t width = 0, height = 0;
    double bvh_build_ms = 0.0;

private:
    vk::Buffer nodes_, prims_;
    vk::Pipeline pipeline_;
};

}  // namespace ff
