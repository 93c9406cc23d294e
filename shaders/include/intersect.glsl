// Ray-primitive intersections shared by every tracer: a line-for-line port of engine/accel/intersect.h
// (same constants, same operations in the same order), unit tested against it in tests/gpu/test_shaders.cpp.
// Keep the two in step: a change on one side only shows up as a test failure, not as a visible artefact.
#ifndef FF_INTERSECT_GLSL
#define FF_INTERSECT_GLSL

// See intersect.h for why each constant has its value.
const float FF_RAY_TINY_DIR = 1e-20;      // kRayTinyDir
const float FF_RAY_PARALLEL_INV = 1e19;   // kRayParallelInv
const float FF_RAY_SLAB_FAR = 3.0e38;     // kRaySlabFar
const float FF_BOX_EXIT_SCALE = 1.0000004; // kBoxExitScale
const float FF_TRIANGLE_MIN_DET = 1e-20;  // kTriangleMinDet

// 1 / dir with tiny components replaced by +-FF_RAY_TINY_DIR (ray_inverse_direction). A plain 1.0 / d is
// equivalent for intersect_box: any |inv| >= FF_RAY_PARALLEL_INV, infinities included, counts as parallel.
vec3 ray_inverse_direction(vec3 dir) {
    vec3 d;
    d.x = abs(dir.x) < FF_RAY_TINY_DIR ? (dir.x < 0.0 ? -FF_RAY_TINY_DIR : FF_RAY_TINY_DIR) : dir.x;
    d.y = abs(dir.y) < FF_RAY_TINY_DIR ? (dir.y < 0.0 ? -FF_RAY_TINY_DIR : FF_RAY_TINY_DIR) : dir.y;
    d.z = abs(dir.z) < FF_RAY_TINY_DIR ? (dir.z < 0.0 ? -FF_RAY_TINY_DIR : FF_RAY_TINY_DIR) : dir.z;
    return 1.0 / d;
}

// The t interval of one axis' slab [lo, hi] (ray_slab). Parallel axes only ask whether the origin is
// inside: the plain formula would give 0 * inf = NaN for an origin on a face.
void ray_slab(float origin, float inv_dir, float lo, float hi, out float t_near, out float t_far) {
    if (abs(inv_dir) >= FF_RAY_PARALLEL_INV) {
        bool inside = origin >= lo && origin <= hi;
        t_near = inside ? -FF_RAY_SLAB_FAR : FF_RAY_SLAB_FAR;
        t_far = inside ? FF_RAY_SLAB_FAR : -FF_RAY_SLAB_FAR;
    } else {
        float t0 = (lo - origin) * inv_dir;
        float t1 = (hi - origin) * inv_dir;
        t_near = min(t0, t1);
        t_far = max(t0, t1);
    }
}

// Slab test with a precomputed reciprocal direction (intersect_ray_box). Returns the entry distance
// (>= tmin), or a value > tmax when the box is missed within [tmin, tmax]; tmax must be finite. The exit
// is widened by FF_BOX_EXIT_SCALE so that round-off never culls a triangle touching its box.
// An inverted box (lo > hi) is NOT reliably a miss: traversals must recognize the empty BVH themselves.
float intersect_box(vec3 o, vec3 inv_d, vec3 lo, vec3 hi, float tmin, float tmax) {
    float nx, fx, ny, fy, nz, fz;
    ray_slab(o.x, inv_d.x, lo.x, hi.x, nx, fx);
    ray_slab(o.y, inv_d.y, lo.y, hi.y, ny, fy);
    ray_slab(o.z, inv_d.z, lo.z, hi.z, nz, fz);
    float enter = max(max(nx, ny), max(nz, tmin));
    float exit_ = min(min(fx, fy), fz) * FF_BOX_EXIT_SCALE;
    exit_ = min(exit_, tmax);
    // The miss value must exceed tmax whatever it is: 2 * tmax overflows to +inf for tmax near FLT_MAX.
    return enter <= exit_ ? enter : max(FF_RAY_SLAB_FAR, 2.0 * tmax);
}

// Two-sided Moller-Trumbore (intersect_ray_triangle without the [tmin, tmax] test, which callers do).
// Returns (t, u, v), u and v the barycentrics of v1 and v2, or t < 0 for a miss; a hit behind the
// origin also returns its (negative) t.
vec3 intersect_triangle(vec3 o, vec3 d, vec3 v0, vec3 v1, vec3 v2) {
    vec3 e1 = v1 - v0;
    vec3 e2 = v2 - v0;
    vec3 p = cross(d, e2);
    float det = dot(e1, p);
    if (abs(det) < FF_TRIANGLE_MIN_DET) return vec3(-1.0);
    float inv_det = 1.0 / det;
    vec3 s = o - v0;
    float u = dot(s, p) * inv_det;
    if (u < 0.0 || u > 1.0) return vec3(-1.0);
    vec3 q = cross(s, e1);
    float v = dot(d, q) * inv_det;
    if (v < 0.0 || u + v > 1.0) return vec3(-1.0);
    return vec3(dot(e2, q) * inv_det, u, v);
}

#endif
