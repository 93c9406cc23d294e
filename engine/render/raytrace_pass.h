// Reference pass (seed 13.2, brute force): meshes and strands (as cylinders) ray traced together
// with stratified supersampling and exact ray-traced shadows (shaders/raytrace.comp). Used as the
// ground truth of the benchmarks and, at low sample counts, as the brute-force competitor.
#pragma once

#include <functional>

#include "render/gpu_scene.h"

namespace ff {

class RaytracePass {
public:
    // Builds one BVH over the scene's triangles and segment boxes (binned SAH, like the meshes').
    static Result<RaytracePass> create(vk::Context& ctx, const GpuScene& scene, uint32_t width, uint32_t height);
    // Renders spp = n * n samples per pixel into the accumulation buffers, in batches of sample rows
    // so that `progress` (done, total samples per pixel) can report between submissions.
    void render(vk::Context& ctx, vk::Timer& timer, const vk::Buffer& frame, const GpuScene& scene, uint32_t n,
                const std::function<void(uint32_t, uint32_t)>& progress);

    vk::Buffer accum, depth;  // vec4 (sum of premultiplied colour, hits) and nearest distance per pixel
    uint32_t width = 0, height = 0;
    double bvh_build_ms = 0.0;

private:
    vk::Buffer nodes_, prims_;
    vk::Pipeline pipeline_;
};

}  // namespace ff
