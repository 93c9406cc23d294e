// Ray-box and ray-triangle tests shared by the CPU BVH (engine/accel/bvh.cpp) and, as a line-for-line
// GLSL port, by the GPU traversal. Keep the arithmetic order (and the constants) identical on both sides:
// the GPU unit tests compare against these functions. Every operation used maps to one GLSL builtin or
// operator (min, max, abs, dot, cross, ?:, componentwise * and /).
#pragma once

#include <glm/glm.hpp>

namespace ff {

// Direction components smaller than this are replaced by +-this before inverting. With an exact 1 / 0 the
// slab test computes 0 * inf = NaN for an origin on a slab plane; with a finite 1e20 every product is
// finite or +-inf, never NaN. Directions this small along an axis are parallel for any practical purpose.
inline constexpr float kRayTinyDir = 1e-20f;

// Scale applied to a box's exit distance: 1 + 2 * gamma(3) (Ize, "Robust BVH Ray Traversal", 2013), which
// bounds the rounding of the slab computation, so that a triangle touching its box's boundary is never
// culled by round-off. It widens the box by a relative 4e-7 and can only add visits, never lose hits.
inline constexpr float kBoxExitScale = 1.0000004f;

// Triangles whose |determinant| (|dir| * twice the area projected onto the plane normal to dir) is below
// this are treated as parallel to the ray. Far below any real triangle, but keeps 1 / det finite.
inline constexpr float kTriangleMinDet = 1e-20f;

// 1 / dir per component, with the tiny-component guard above. Compute once per ray.
inline glm::vec3 ray_inverse_direction(glm::vec3 dir) {
    glm::vec3 d;
    d.x = glm::abs(dir.x) < kRayTinyDir ? (dir.x < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.x;
    d.y = glm::abs(dir.y) < kRayTinyDir ? (dir.y < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.y;
    d.z = glm::abs(dir.z) < kRayTinyDir ? (dir.z < 0.0f ? -kRayTinyDir : kRayTinyDir) : dir.z;
    return 1.0f / d;
}

// Slab test of the ray origin + t * dir against [lo, hi], t restricted to [tmin, tmax]. Returns whether
// the intervals overlap and writes the entry distance (>= tmin) to t_enter; t_enter is written even on a
// miss (GLSL: out float). An inverted box (lo > hi on an axis) is NOT reliably a miss with this test.
inline bool intersect_ray_box(glm::vec3 origin, glm::vec3 inv_dir, glm::vec3 lo, glm::vec3 hi, float tmin,
                              float tmax, float& t_enter) {
    glm::vec3 t0 = (lo - origin) * inv_dir;
    glm::vec3 t1 = (hi - origin) * inv_dir;
    glm::vec3 t_near = glm::min(t0, t1);
    glm::vec3 t_far = glm::max(t0, t1);
    float enter = glm::max(glm::max(t_near.x, t_near.y), glm::max(t_near.z, tmin));
    float exit = glm::min(glm::min(t_far.x, t_far.y), t_far.z) * kBoxExitScale;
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
