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

// Unit tangents (root to tip) at the segment's two ends: the segment's own direction averaged
// with its neighbour's, so shading is continuous across joints. t is the segment's own tangent.
void segment_tangents(uvec2 seg, vec3 t, out vec3 tan0, out vec3 tan1) {
    uint i0 = seg.x;
    tan0 = t;
    tan1 = t;
    if ((seg.y & FF_SEG_ROOT) == 0u) {
        vec3 dp = points[i0].xyz - points[i0 - 1u].xyz;
        if (dot(dp, dp) > 0.0) tan0 = normalize(normalize(dp) + t);
    }
    if ((seg.y & FF_SEG_TIP) == 0u) {
        vec3 dn = points[i0 + 2u].xyz - points[i0 + 1u].xyz;
        if (dot(dn, dn) > 0.0) tan1 = normalize(t + normalize(dn));
    }
}

#endif
