// Exact fraction of a pixel square covered by a strand segment's screen footprint.
//
// A segment's footprint is a convex polygon in pixel coordinates: the ribbon between its two joint
// edges (mitred at interior joints, so consecutive segments of a strand share an edge exactly and
// tile without gaps or overlap), plus, at the strand's root and tip, the projected half-ellipse of
// the cylinder's end (semi-axes: half width across, half width * |cos(angle to the view ray)| along),
// so that a strand seen end-on covers its disc. The coverage A of pixel (x, y) is the area of the
// footprint clipped to [x, x+1] x [y, y+1]: no minimum width, exact for any width.
#ifndef FF_COVERAGE_GLSL
#define FF_COVERAGE_GLSL

#define FF_FOOTPRINT_MAX 10
#define FF_CLIP_MAX 16

struct Footprint {
    vec2 v[FF_FOOTPRINT_MAX];
    uint n;
};

// Radius factor that gives the 5-point half-polygon (at 0, 45, 90, 135, 180 degrees) the area of
// the half-disc it stands for: sin(45)(rho + rho^2) = pi / 2.
#define FF_CAP_RHO 1.0720950

void footprint_cap(inout Footprint f, vec2 centre, vec2 across, vec2 along, float half_across, float half_along) {
    // From +across through +along to -across.
    const float c45 = 0.70710678;
    f.v[f.n++] = centre + FF_CAP_RHO * (half_across * c45 * across + half_along * c45 * along);
    f.v[f.n++] = centre + FF_CAP_RHO * (half_along * along);
    f.v[f.n++] = centre + FF_CAP_RHO * (-half_across * c45 * across + half_along * c45 * along);
}

// Clips polygon (in, n) against the half-plane sign * (p[axis] - bound) <= 0.
uint clip_axis(inout vec2 poly[FF_CLIP_MAX], uint n, int axis, float bound, float sign_) {
    vec2 outp[FF_CLIP_MAX];
    uint m = 0u;
    if (n == 0u) return 0u;
    vec2 prev = poly[n - 1u];
    float dp = sign_ * (prev[axis] - bound);
    for (uint i = 0u; i < n; ++i) {
        vec2 cur = poly[i];
        float dc = sign_ * (cur[axis] - bound);
        if (dc <= 0.0) {
            if (dp > 0.0 && m < FF_CLIP_MAX) outp[m++] = mix(prev, cur, dp / (dp - dc));
            if (m < FF_CLIP_MAX) outp[m++] = cur;
        } else if (dp <= 0.0 && m < FF_CLIP_MAX) {
            outp[m++] = mix(prev, cur, dp / (dp - dc));
        }
        prev = cur;
        dp = dc;
    }
    for (uint i = 0u; i < m; ++i) poly[i] = outp[i];
    return m;
}

// Area of footprint f inside the unit square with lower corner `pixel`. Coordinates are taken
// relative to the pixel to keep float precision for sub-pixel widths.
float footprint_coverage(Footprint f, vec2 pixel) {
    vec2 poly[FF_CLIP_MAX];
    for (uint i = 0u; i < f.n; ++i) poly[i] = f.v[i] - pixel;
    uint n = f.n;
    n = clip_axis(poly, n, 0, 0.0, -1.0);
    n = clip_axis(poly, n, 0, 1.0, 1.0);
    n = clip_axis(poly, n, 1, 0.0, -1.0);
    n = clip_axis(poly, n, 1, 1.0, 1.0);
    float a = 0.0;
    for (uint i = 0u; i < n; ++i) {
        vec2 p = poly[i];
        vec2 q = poly[(i + 1u) % n];
        a += p.x * q.y - q.x * p.y;
    }
    return min(abs(0.5 * a), 1.0);
}

// Builds the footprint of a segment from screen points s0 -> s1 with half widths h0, h1 (pixels).
// n0, n1: unit normals of the joint edges at each end (perpendicular to the segment at a root or
// tip, the mitre direction at an interior joint); m0, m1: half lengths of the joint edges.
// cap0 / cap1: half-along extent of the root / tip cap in pixels (0: no cap).
Footprint segment_footprint(vec2 s0, vec2 s1, vec2 n0, float m0, vec2 n1, float m1, float h0, float h1,
                            float cap0, float cap1) {
    Footprint f;
    f.n = 0u;
    vec2 d = s1 - s0;
    float len = length(d);
    vec2 a = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 perp = vec2(-a.y, a.x);
    f.v[f.n++] = s0 + n0 * m0;
    f.v[f.n++] = s1 + n1 * m1;
    if (cap1 > 0.0) footprint_cap(f, s1, perp, a, h1, cap1);
    f.v[f.n++] = s1 - n1 * m1;
    f.v[f.n++] = s0 - n0 * m0;
    if (cap0 > 0.0) footprint_cap(f, s0, -perp, -a, h0, cap0);
    return f;
}

#endif
