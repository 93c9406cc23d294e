// Binned-SAH bounding volume hierarchy over all triangles of a scene, built on the CPU and uploaded as is
// (layout: gpu::GpuBvhNode in shaders/include/ff_shared.h).
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "ff_shared.h"

namespace ff {

// Upper bound on the depth of any leaf (root = depth 0) for fewer than 2^32 triangles, so a traversal
// stack of kBvhMaxDepth entries always suffices for the push-far-child, descend-near-child loop.
inline constexpr uint32_t kBvhMaxDepth = 64;
// Leaves hold at most this many triangles.
inline constexpr uint32_t kBvhMaxLeafSize = 8;

// Invariants (checked by tests/cpu/test_bvh.cpp):
//  - nodes[0] is the root. Interior: count == 0, children at left_or_first and left_or_first + 1 (always
//    > 0, siblings adjacent). Leaf: 1 <= count <= kBvhMaxLeafSize triangles, global ids
//    prims[left_or_first .. left_or_first + count). left_or_first / count are float bits in lo.w / hi.w.
//  - Every triangle id appears exactly once in prims; prims.size() == triangle count.
//  - A node's box contains its children's boxes (interior) or its triangles (leaf).
//  - Empty input: nodes = {root} with count == 0, left_or_first == 0 and an inverted box (lo = 1e30,
//    hi = -1e30), prims empty. An interior node never has children at 0, so a traversal recognizes the
//    empty BVH by root count == 0 && left_or_first == 0 and must report a miss without descending
//    (the slab test alone does not reject inverted boxes).
struct Bvh {
    std::vector<gpu::GpuBvhNode> nodes;
    std::vector<uint32_t> prims;  // global triangle ids in leaf order
};

// Builds over tri_vertices (3 per triangle; global triangle id = index / 3). Positions must be finite
// (FF_CHECK). Zero-area and coincident triangles are fine. Single-threaded, prints nothing.
Bvh build_bvh(std::span<const glm::vec3> tri_vertices);

// Decoded node fields.
inline uint32_t bvh_left_or_first(const gpu::GpuBvhNode& n) { return std::bit_cast<uint32_t>(n.lo.w); }
inline uint32_t bvh_count(const gpu::GpuBvhNode& n) { return std::bit_cast<uint32_t>(n.hi.w); }
inline bool bvh_is_empty(const Bvh& bvh) {
    return bvh.nodes.empty() || (bvh_count(bvh.nodes[0]) == 0 && bvh_left_or_first(bvh.nodes[0]) == 0);
}

struct Hit {
    float t;
    uint32_t prim;  // global triangle id
    float u, v;     // barycentrics of the triangle's second and third vertex
};

// Closest hit with tmin < t < tmax (intersect_ray_triangle, two-sided), or nullopt. tri_vertices must be
// the array the BVH was built from. dir need not be normalized; t is in units of |dir|.
std::optional<Hit> bvh_closest_hit(const Bvh& bvh, std::span<const glm::vec3> tri_vertices, glm::vec3 origin,
                                   glm::vec3 dir, float tmin, float tmax);

// Reference: tests every triangle in id order (equal t: the lowest id wins).
std::optional<Hit> brute_force_closest_hit(std::span<const glm::vec3> tri_vertices, glm::vec3 origin,
                                           glm::vec3 dir, float tmin, float tmax);

}  // namespace ff
