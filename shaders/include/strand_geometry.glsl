// A strand segment's geometry, shared by every hair method. The includer declares points (vec4[]:
// xyz + diameter) and segments (uvec2[], see ff_shared.h).
#ifndef FF_STRAND_GEOMETRY_GLSL
#define FF_STRAND_GEOMETRY_GLSL

// A draw-list segment's points: previous, a, b, next (see GpuDrawSegment).
void draw_points(GpuDrawSegment d, out uint prev, out uint a, out uint b, out uint next) {
    a = d.v.x;
    b = a + (d.v.z & 0xffu);
    prev = a - ((d.v.z >> 8) & 0xffu);
    next = b + ((d.v.z >> 16) & 0xffu);
}

// Unit tangent at point p between its neighbours q (before) and r (after) along the strand,
// either of which may equal p (at a root or tip): the two directions averaged, so shading is
// continuous across joints.
vec3 tangent(vec3 q, vec3 p, vec3 r) {
    vec3 t = vec3(0.0);
    if (dot(p - q, p - q) > 0.0) t += normalize(p - q);
    if (dot(r - p, r - p) > 0.0) t += normalize(r - p);
    return dot(t, t) > 0.0 ? normalize(t) : vec3(0.0, 1.0, 0.0);
}

// Tangents at the two ends of a full-detail segment record (uvec2, see ff_shared.h).
void segment_tangents(uvec2 seg, out vec3 tan0, out vec3 tan1) {
    uint i0 = seg.x;
    vec3 a = points[i0].xyz, b = points[i0 + 1u].xyz;
    vec3 q = (seg.y & FF_SEG_ROOT) != 0u ? a : points[i0 - 1u].xyz;
    vec3 r = (seg.y & FF_SEG_TIP) != 0u ? b : points[i0 + 2u].xyz;
    tan0 = tangent(q, a, b);
    tan1 = tangent(a, b, r);
}

#endif
