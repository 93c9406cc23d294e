// Ray-box and ray-triangle tests shared by the CPU BVH (engine/accel/bvh.cpp) and, as a line-for-line
// GLSL port, by the GPU traversal. Keep the arithmetic order (and the constants) identical on both sides:
// the GPU unit tests compare against these functions. Every operation used maps to one GLSL builtin or
// operator (min, max, abs, dot, cross, ?:, comparisons, componentwise * and /).
#pragma once

#include <glm/glm.hpp>

namespace ff {

// Direction components smaller than this are replaced by +-this before inverting, so 1 / dir is finite.
// Such axes count as parallel (see kRayParallelInv): the ray moves less than 1e-19 per unit of t along them.
inline constexpr float kRayTinyDir = 1e-20f;
// |inv_dir| at or above this marks an axis the ray is parallel to. The slab test then only asks whether the
// origin lies within the slab: the plain formula would give 0 * inf = NaN, or with the finite substitute a
// wrong exit at t ~ 0 for origins on (or within 1e-19 of) a face.
inline constexpr float kRayParallelInv = 1e19f;
// "Unbounded" slab distance for parallel axes; finite so that scaling it by kBoxExitScale stays finite.
inline constexpr float kRaySlabFar = 3.0e38f;

// Scale applied to a box's exit distance: 1 + 2 * gamma(3) (Ize, "Robust BVH Ray Traversal", 2013), which
// bounds the rounding of the slab computation, so that a triangle touching its box's boundary is never
// culled by round-off. It widens the box by a relative 4e-7 and can only add visits, never lose hits.
inline constexpr float kBoxExitScale = 1.0000004f;

// Triangles whose |determinant| (|dir| * twice the area projected onto the plane normal to dir) is below
// this are treated as parallel to the ray. Far below any real triangle, but keeps 1 / det finite.
inline constexpr float kTriangleMinDet = 1e-20f;

// 1 / dir per component, with the tiny-component substitute above. Compute once per ray.
inline glm::vec3 ray_inverse_direction(glm::vec3 dir) {
    glm::vec3 d;
    d.x = glm::abs(dir.x) < kRayTinyDir ? (dir.x < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.x;
    d.y = glm::abs(dir.y) < kRayTinyDir ? (dir.y < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.y;
    d.z = glm::abs(dir.z) < kRayTinyDir ? (dir.z < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.z;
    return 1.0f / d;
}

// The t interval in which the ray lies within one axis' slab [lo, hi] (GLSL: out float t_near, t_far).
// Empty (t_near > t_far) when parallel and outside; inverted slabs (lo > hi) are empty when parallel.
inline void ray_slab(float origin, float inv_dir, float lo, float hi, float& t_near, float& t_far) {
    if (glm::abs(inv_dir) >= kRayParallelInv) {
        const bool inside = origin >= lo && origin <= hi;
        t_near = inside ? -kRaySlabFar : kRaySlabFar;
        t_far = inside ? kRaySlabFar : -kRaySlabFar;
    } else {
        const float t0 = (lo - origin) * inv_dir;
        const float t1 = (hi - origin) * inv_dir;
        t_near = glm::min(t0, t1);
        t_far = glm::max(t0, t1);
    }
}

// Slab test of the ray origin + t * dir against [lo, hi], t restricted to [tmin, tmax]. Returns whether
// the intervals overlap and writes the entry distance (>= tmin) to t_enter; t_enter is written even on a
// miss (GLSL: out float). An inverted box (lo > hi) is NOT reliably a miss with this test.
inline bool intersect_ray_box(glm::vec3 origin, glm::vec3 inv_dir, glm::vec3 lo, glm::vec3 hi, float tmin,
                              float tmax, float& t_enter) {
    float nx, fx, ny, fy, nz, fz;
    ray_slab(origin.x, inv_dir.x, lo.x, hi.x, nx, fx);
    ray_slab(origin.y, inv_dir.y, lo.y, hi.y, ny, fy);
    ray_slab(origin.z, inv_dir.z, lo.z, hi.z, nz, fz);
    float enter = glm::max(glm::max(nx, ny), glm::max(nz, tmin));
    float exit = glm::min(glm::min(fx, fy), fz) * kBoxExitScale;
    exit = glm::min(exit, tmax);
    t_enter = enter;
    return enter <= exit;
}

// Möller–Trumbore, two-sided. On a hit with tmin < t < tmax writes t and the barycentrics (u, v) of
// v1 and v2 (the hit point is (1 - u - v) * v0 + u * v1 + v * v2) and returns true; on a miss leaves
// t, u, v unchanged (GLSL: inout). The open interval makes a closest-hit loop keep the first of equal hits.
inline bool intersect_ray_triangle(glm::vec3 origin, glm::vec3 dir, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                                   float tmin, float tmax, float& t, float& u, float& v) {
    glm::vec3 e1 = v1 - v0;
    glm::vec3 e2 = v2 - v0;
    glm::vec3 p = glm::cross(dir, e2);
    float det = glm::dot(e1, p);
    if (glm::abs(det) < kTriangleMinDet) return false;
    float inv_det = 1.0f / det;
    glm::vec3 s = origin - v0;
    float uu = glm::dot(s, p) * inv_det;
    if (uu < 0.0f || uu > 1.0f) return false;
    glm::vec3 q = glm::cross(s, e1);
    float vv = glm::dot(dir, q) * inv_det;
    if (vv < 0.0f || uu + vv > 1.0f) return false;
    float tt = glm::dot(e2, q) * inv_det;
    if (!(tt > tmin && tt < tmax)) return false;
    t = tt;
    u = uu;
    v = vv;
    return true;
}

}  // namespace ff
