// Ray-primitive intersections shared by every tracer (and unit tested against engine/accel/intersect.h).
#ifndef FF_INTERSECT_GLSL
#define FF_INTERSECT_GLSL

// Two-sided Moller-Trumbore. Returns (t, u, v) with t < 0 for a miss.
vec3 intersect_triangle(vec3 o, vec3 d, vec3 v0, vec3 v1, vec3 v2) {
    vec3 e1 = v1 - v0;
    vec3 e2 = v2 - v0;
    vec3 p = cross(d, e2);
    float det = dot(e1, p);
    if (abs(det) < 1e-12) return vec3(-1.0);
    float inv = 1.0 / det;
    vec3 s = o - v0;
    float u = dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) return vec3(-1.0);
    vec3 q = cross(s, e1);
    float v = dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0) return vec3(-1.0);
    return vec3(dot(e2, q) * inv, u, v);
}

// Slab test with a precomputed reciprocal direction. Returns the entry distance, or a value > tmax
// when the box is missed within [tmin, tmax].
float intersect_box(vec3 o, vec3 inv_d, vec3 lo, vec3 hi, float tmin, float tmax) {
    vec3 t0 = (lo - o) * inv_d;
    vec3 t1 = (hi - o) * inv_d;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float enter = max(max(tn.x, tn.y), max(tn.z, tmin));
    float leave = min(min(tf.x, tf.y), min(tf.z, tmax));
    return enter <= leave ? enter : 3.0e38;
}

#endif
