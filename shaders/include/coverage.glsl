// Exact fraction of a pixel square covered by a strand segment's screen footprint.
//
// A segment's footprint is the quadrilateral between its two joint edges (mitred at interior joints,
// so that consecutive segments of a strand share an edge exactly and tile without gaps or overlap),
// plus, at the strand's root and tip, half the image of its round end (a ball: semi-axes the half
// width across and the ball's extent along, strand.comp), so that a strand seen end-on covers its
// disc. The coverage A of pixel (x, y) is the area of the footprint inside
// [x, x+1] x [y, y+1]: no minimum width, exact for any width.
//
// The area is computed by Green's theorem rather than by clipping: for the unit square,
//   area(P n S) = sum over the edges of P of  integral of clamp(x, 0, 1) dy  over the edge's part
//                 with 0 <= y <= 1,
// which needs no per-lane arrays (clipping does, and lavapipe runs those through memory).
#ifndef FF_COVERAGE_GLSL
#define FF_COVERAGE_GLSL




// Signed integral of clamp(x, 0, 1) dy along the edge a -> b, restricted to 0 <= y <= 1.
// a and b are relative to the pixel's lower corner.
float edge_integral(vec2 a, vec2 b) {
    float dy = b.y - a.y;
    if (dy == 0.0) return 0.0;
    float ylo = clamp(min(a.y, b.y), 0.0, 1.0);
    float yhi = clamp(max(a.y, b.y), 0.0, 1.0);
    if (yhi <= ylo) return 0.0;
    float slope = (b.x - a.x) / dy;
    float xl = a.x + (ylo - a.y) * slope;
    float xh = a.x + (yhi - a.y) * slope;
    float dx = xh - xl;
    // Integral of clamp(x, 0, 1) over [xl, xh] without cancellation: (b^2 - a^2) / 2 as (b - a)(a + b) / 2 on the
    // clamped ends plus the length beyond 1; every difference is of nearby floats, hence exact.
    float ca = clamp(xl, 0.0, 1.0), cb = clamp(xh, 0.0, 1.0);
    float mean = dx != 0.0 ? ((cb - ca) * (0.5 * (ca + cb)) + (max(xh, 1.0) - max(xl, 1.0))) / dx : clamp(xl, 0.0, 1.0);
    float v = (yhi - ylo) * mean;
    return dy > 0.0 ? v : -v;
}

// A segment's footprint: quad q0..q3 (in order around it) and up to two caps, each a 5-gon whose
// first and last vertices are the ends of the quad edge it stands on.
struct Footprint {
    vec2 q0, q1, q2, q3;
    bool cap0, cap1;
    vec2 c00, c01, c02;  // root cap arc (from q3 to q0)
    vec2 c10, c11, c12;  // tip cap arc (from q1 to q2)
    // (Members, not arrays: lavapipe keeps a struct's arrays in memory, and every coverage test read them.)
};

// Radius factor that gives the 5-point half-polygon (at 0, 45, 90, 135, 180 degrees) the area of
// the half-ellipse it stands for: sin(45)(rho + rho^2) = pi / 2.
#define FF_CAP_RHO 1.0720950

void cap_arc(vec2 centre, vec2 across, vec2 along, float half_across, float half_along, out vec2 a0, out vec2 a1,
             out vec2 a2) {
    // From +across through +along to -across.
    const float c45 = 0.70710678;
    a0 = centre + FF_CAP_RHO * (half_across * c45 * across + half_along * c45 * along);
    a1 = centre + FF_CAP_RHO * (half_along * along);
    a2 = centre + FF_CAP_RHO * (-half_across * c45 * across + half_along * c45 * along);
}

// Builds the footprint of a segment from screen points s0 -> s1 with half widths h0, h1 (pixels).
// n0, n1: unit normals of the joint edges at each end (perpendicular to the segment at a root or
// tip, the mitre direction at an interior joint), on the segment's left; m0, m1: half lengths of
// the joint edges. cap0 / cap1: half-along extent of the root / tip cap in pixels (0: no cap).
Footprint segment_footprint(vec2 s0, vec2 s1, vec2 n0, float m0, vec2 n1, float m1, float h0, float h1,
                            float cap0, float cap1) {
    Footprint f;
    vec2 d = s1 - s0;
    float len = length(d);
    vec2 a = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 perp = vec2(-a.y, a.x);
    f.q0 = s0 + n0 * m0;
    f.q1 = s1 + n1 * m1;
    f.q2 = s1 - n1 * m1;
    f.q3 = s0 - n0 * m0;
    f.cap0 = cap0 > 0.0;
    f.cap1 = cap1 > 0.0;
    cap_arc(s1, perp, a, h1, cap1, f.c10, f.c11, f.c12);
    cap_arc(s0, -perp, -a, h0, cap0, f.c00, f.c01, f.c02);
    return f;
}

// Area of footprint f inside the unit square with lower corner `pixel`.
float footprint_coverage(Footprint f, vec2 pixel) {
    vec2 q0 = f.q0 - pixel, q1 = f.q1 - pixel, q2 = f.q2 - pixel, q3 = f.q3 - pixel;
    float a = edge_integral(q0, q1) + edge_integral(q1, q2) + edge_integral(q2, q3) + edge_integral(q3, q0);
    float area = abs(a);
    // Each cap is a polygon of its own, closed along the quad edge it shares (disjoint interiors).
    if (f.cap1) {
        vec2 p0 = f.c10 - pixel, p1 = f.c11 - pixel, p2 = f.c12 - pixel;
        area += abs(edge_integral(q1, p0) + edge_integral(p0, p1) + edge_integral(p1, p2) + edge_integral(p2, q2) +
                    edge_integral(q2, q1));
    }
    if (f.cap0) {
        vec2 p0 = f.c00 - pixel, p1 = f.c01 - pixel, p2 = f.c02 - pixel;
        area += abs(edge_integral(q3, p0) + edge_integral(p0, p1) + edge_integral(p1, p2) + edge_integral(p2, q0) +
                    edge_integral(q0, q3));
    }
    return min(area, 1.0);
}

// floor(v) as integers, for |v| <= 2^22 (v is clamped there): adding 1.5 x 2^23 leaves the integer in
// the low mantissa bits. lavapipe converts float to int one lane at a time; this is two vector instructions.
ivec2 floor_int(vec2 v) {
    vec2 f = floor(clamp(v, vec2(-4194304.0), vec2(4194304.0)));
    return floatBitsToInt(f + 12582912.0) - 0x4B400000;
}

// Bounding box of the footprint (pixel coordinates).
void footprint_bounds(Footprint f, out vec2 lo, out vec2 hi) {
    lo = min(min(f.q0, f.q1), min(f.q2, f.q3));
    hi = max(max(f.q0, f.q1), max(f.q2, f.q3));
    if (f.cap0) {
        lo = min(lo, min(min(f.c00, f.c01), f.c02));
        hi = max(hi, max(max(f.c00, f.c01), f.c02));
    }
    if (f.cap1) {
        lo = min(lo, min(min(f.c10, f.c11), f.c12));
        hi = max(hi, max(max(f.c10, f.c11), f.c12));
    }
}

#endif
