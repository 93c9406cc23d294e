// A draw-list segment's screen footprint, as every strand visibility pass builds it (strand.comp's
// per-pixel lists, strand_bin.comp's tile bins and strand_tile.comp's tile resolve): projected ends,
// exact silhouette half widths (camera.glsl), mitred joints shared bit for bit with the neighbouring
// segment, and round ends as caps (coverage.glsl). The includer declares points, colors and segments
// (see strand.comp) and includes ff_shared.h, frame.glsl, camera.glsl, coverage.glsl and
// strand_geometry.glsl first.
#ifndef FF_STRAND_RASTER_GLSL
#define FF_STRAND_RASTER_GLSL

const float FF_NEAR = 1e-4;

vec2 screen_dir(vec2 a, vec2 b, vec2 fallback) {
    vec2 d = b - a;
    float l = length(d);
    return l > 1e-7 ? d / l : fallback;
}

// Joint edge at screen point s between screen directions din and dout: unit normal (on dout's left) and
// half length, for a strand of the given diameter there (its exact silhouette half width across the
// edge's normal, camera.glsl). Both segments meeting at a joint compute it from the same inputs, so they
// build a bit-identical shared edge.
void joint(vec2 din, vec2 dout, float diameter, vec3 s, out vec2 n, out float m) {
    vec2 bis = din + dout;
    float bl = length(bis);
    if (bl < 1e-4) {  // folds back on itself: a plain butt edge
        n = vec2(-dout.y, dout.x);
        m = camera_strand_half_width(frame.camera, diameter, s, n);
        return;
    }
    bis /= bl;
    n = vec2(-bis.y, bis.x);
    // cos of half the turn angle. Mitres are limited to 4 half widths.
    float c = sqrt(max(0.5 * (1.0 + dot(din, dout)), 0.0));
    m = camera_strand_half_width(frame.camera, diameter, s, n) / max(c, 0.25);
}

struct SegmentRaster {
    Footprint f;
    vec3 s0, s1;      // screen ends: pixel x, y and view depth
    vec4 P0, P1;      // world ends (w = drawn diameter)
    vec2 a;           // unit screen direction s0 -> s1
    float slen;       // screen length
    float reach;      // no part of the footprint is farther than this from the centre line segment (pixels)
    uint i0, i1;      // point indices
};

// Builds segment s's footprint; false when it draws nothing (an empty draw-list slot, a degenerate
// segment, or one crossing the camera plane).
bool segment_raster(uint s, out SegmentRaster r) {
    GpuCamera cam = frame.camera;
    GpuDrawSegment seg = segments[s];
    uint ip, in_;
    draw_points(seg, ip, r.i0, r.i1, in_);
    bool root = (seg.v.y & FF_SEG_ROOT) != 0u;
    bool tip = (seg.v.y & FF_SEG_TIP) != 0u;
    r.P0 = points[r.i0];
    r.P1 = points[r.i1];
    float widen = uintBitsToFloat(seg.v.w);  // level of detail: kept strands are widened
    if (!(widen > 0.0)) return false;         // an empty slot of the draw list
    r.P0.w *= widen;
    r.P1.w *= widen;
    if (!(length(r.P1.xyz - r.P0.xyz) > 0.0)) return false;  // a degenerate segment covers nothing

    r.s0 = camera_project(cam, r.P0.xyz);
    r.s1 = camera_project(cam, r.P1.xyz);
    if (r.s0.z <= FF_NEAR || r.s1.z <= FF_NEAR) return false;  // segments crossing the camera plane are not drawn

    // Neighbours, for mitred joints.
    vec3 sp = r.s0, sn = r.s1;
    if (!root) sp = camera_project(cam, points[ip].xyz);
    if (!tip) sn = camera_project(cam, points[in_].xyz);

    r.a = screen_dir(r.s0.xy, r.s1.xy, vec2(1.0, 0.0));
    vec2 perp = vec2(-r.a.y, r.a.x);
    // The silhouette's exact half widths across the segment (camera.glsl); interior joints take theirs
    // across the mitre.
    float h0 = camera_strand_half_width(cam, r.P0.w, r.s0, perp);
    float h1 = camera_strand_half_width(cam, r.P1.w, r.s1, perp);
    vec2 n0 = perp, n1 = perp;
    float m0 = h0, m1 = h1;
    if (!root && sp.z > FF_NEAR) joint(screen_dir(sp.xy, r.s0.xy, r.a), r.a, r.P0.w, r.s0, n0, m0);
    if (!tip && sn.z > FF_NEAR) joint(r.a, screen_dir(r.s1.xy, sn.xy, r.a), r.P1.w, r.s1, n1, m1);
    // Round ends (README "Conventions"): the root and tip are balls of the strand's diameter, whose image
    // is (to first order) the ellipse with support r |J^T n| in every screen direction n; the cap is its
    // half beyond the end edge: half width across, and along the segment its extent in that direction.
    float cap0 = root ? camera_strand_half_width(cam, r.P0.w, r.s0, -r.a) : 0.0;
    float cap1 = tip ? camera_strand_half_width(cam, r.P1.w, r.s1, r.a) : 0.0;
    r.f = segment_footprint(r.s0.xy, r.s1.xy, n0, m0, n1, m1, h0, h1, cap0, cap1);
    r.slen = length(r.s1.xy - r.s0.xy);
    r.reach = max(max(m0, m1), FF_CAP_RHO * max(cap0, cap1));
    return true;
}

// Perspective-correct parameter of screen point c (its projection onto the image of the segment with screen
// ends s0, s1 (z: view depth), unit screen direction a and screen length slen).
float screen_param(vec3 s0, vec3 s1, vec2 a, float slen, vec2 c) {
    float along = dot(c - s0.xy, a);
    float sc = slen > 1e-6 ? clamp(along / slen, 0.0, 1.0) : 0.5;
    return sc * s0.z / ((1.0 - sc) * s1.z + sc * s0.z);
}
float segment_param(SegmentRaster r, vec2 c) { return screen_param(r.s0, r.s1, r.a, r.slen, c); }

#endif
