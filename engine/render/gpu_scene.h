// Scene geometry on the device: triangles (+ BVH, + BLAS/TLAS where ray queries are used) and
// strands. Uploaded once per scene; passes only read it.
#pragma once

#include <vector>

#include "scene/scene_geometry.h"
#include "vk/resources.h"

namespace ff {

// A Vulkan acceleration structure and the buffer that holds it.
// A list of strand segments as drawn from one view (GpuDrawSegment, the full list's layout with empty
// slots), the per-strand (first, count) ranges in it, and, for lists the level-of-detail pass writes
// (one per view), its statistics (FF_LOD_COUNT uints). The full-detail list belongs to the scene and
// has no statistics buffer: its counts are the scene's.
struct DrawList {
    vk::Buffer segments, strands, counts;
    uint32_t capacity_segments = 0, capacity_strands = 0;
};

class AccelStructure {
public:
    AccelStructure() = default;
    AccelStructure(AccelStructure&& o) noexcept { *this = std::move(o); }
    AccelStructure& operator=(AccelStructure&& o) noexcept;
    ~AccelStructure() { reset(); }
    void reset();

    VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
    VkDeviceAddress address = 0;
    vk::Buffer storage;
    vk::Context* ctx = nullptr;
};

struct GpuScene {
    // Meshes: 3 vec4 per triangle (w of the first = mesh index), 3 normals, one albedo per mesh.
    vk::Buffer tri_pos, tri_nrm, mesh_materials;
    vk::Buffer bvh_nodes, bvh_prims;
    uint32_t triangle_count = 0;
    std::vector<AccelStructure> blas;
    AccelStructure tlas;
    bool has_tlas = false;
    // Strands.
    vk::Buffer points, colors, segments, strand_material, hair_materials;
    uint32_t drawn_strand_count = 0;  // strands with >= 1 segment
    DrawList full;                    // every segment at full detail; full.strands: per drawn strand, GPU
                                      // order, (first segment, count) — also what the LOD pass walks
    uint32_t point_count = 0, segment_count = 0, strand_count = 0;
    // CPU copies of what the reference tracer builds its BVH from (triangle soup, segment records
    // in GPU order, points with diameters).
    std::vector<glm::vec3> cpu_triangles;
    std::vector<glm::uvec2> cpu_segments;
    std::vector<glm::vec4> cpu_points;
    Bounds bounds;
    Bounds hair_bounds;
    double bvh_build_ms = 0.0, accel_build_ms = 0.0;
};

// spatial_order: submit strands in Morton order of their middle point (faster; off only to test
// that the result does not depend on the order). reuse_meshes: a scene uploaded from the same meshes (a
// sequence whose strands change from frame to frame), whose triangle buffers, BVH and acceleration structures are
// taken over instead of built again; it keeps only its strands.
Result<GpuScene> upload_scene(vk::Context& ctx, const SceneGeometry& geometry, bool build_ray_query,
                              bool spatial_order = true, GpuScene* reuse_meshes = nullptr);

}  // namespace ff
