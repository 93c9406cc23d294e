// Sub-pixel coverage masks for the A-buffer (Carpenter 1984): which of a pixel's 8 x 8 samples lie in
// a convex polygon. Sample (i, j) sits at ((i + 0.5) / 8, (j + 0.5) / 8) of the pixel and is bit
// 8 j + i of the mask (x: bits of word 0 for rows 0-3, of word 1 for rows 4-7). A polygon is cut
// into one span per sample row by its edges' half planes; no per-lane arrays (lavapipe runs those
// through memory).
#ifndef FF_COVERAGE_MASK_GLSL
#define FF_COVERAGE_MASK_GLSL

// The rows of samples are cut by each edge's half plane: edge p -> q of a polygon of orientation o (+1:
// counter-clockwise in pixel coordinates, -1: clockwise) bounds row j's span on the right (right = true: x <=
// bound) or the left at x8 = base + (j + c) * inv, in sample units (x8 = 8 x - 0.5: sample i sits at x8 = i).
// Set up once per edge, it costs an add, a multiply-add and a min or max per row. A horizontal edge bounds no
// row on its inner side and empties every row on its outer side (inv = +-1e20 drives the bound to the
// excluding side of the row; a row exactly on the edge, where j + c = 0, keeps base = 1e10: no bound); an edge
// of zero length bounds nothing.
struct EdgeRows {
    float base, c, inv;
    bool right;
};

EdgeRows edge_rows(vec2 p, vec2 q, float o) {
    vec2 d = q - p;
    EdgeRows e;
    e.c = 0.5 - 8.0 * p.y;
    if (d.y == 0.0) {
        e.right = true;
        e.base = 1e10;
        e.inv = 1e20 * sign(o * d.x);
    } else {
        e.right = o * d.y > 0.0;
        e.base = 8.0 * p.x - 0.5;
        e.inv = d.x / d.y;
    }
    return e;
}

void edge_row(EdgeRows e, float j, inout float xl, inout float xr) {
    float x = e.base + (j + e.c) * e.inv;
    xr = e.right ? min(xr, x) : xr;
    xl = e.right ? xl : max(xl, x);
}

// Row byte: the samples i of a row with xl <= i <= xr (sample units).
uint span_bits8(float xl, float xr) {
    // The clamped, integral sample indices are converted by adding 2^23 and reading the low mantissa bits:
    // lavapipe converts float to int one lane at a time, a float add is one vector instruction.
    const float MAGIC = 8388608.0;  // 2^23: the ulp is 1
    uint l = floatBitsToUint(clamp(ceil(xl), 0.0, 8.0) + MAGIC) & 0xfu;            // first sample: 0..8
    uint h1 = floatBitsToUint(clamp(floor(xr), -1.0, 7.0) + (MAGIC + 1.0)) & 0xfu;  // last + 1: 0..8
    return l < h1 ? (0xffu >> (8u - h1)) & (0xffu << l) : 0u;
}

// Row byte: the samples of a row whose x (pixel units) lies in [xl, xr].
uint span_bits(float xl, float xr) { return span_bits8(xl * 8.0 - 0.5, xr * 8.0 - 0.5); }

float polygon_orientation(vec2 a, vec2 b, vec2 c, vec2 d) {
    vec2 ac = c - a, bd = d - b;
    return ac.x * bd.y - ac.y * bd.x >= 0.0 ? 1.0 : -1.0;  // twice the signed area of a quadrilateral
}

// The rows of samples inside edges e0 .. e3 (and e4 when `five`: callers pass a constant, so the test folds).
uvec2 rows_mask(EdgeRows e0, EdgeRows e1, EdgeRows e2, EdgeRows e3, EdgeRows e4, bool five) {
    uvec2 m = uvec2(0u);
    for (uint j = 0u; j < 8u; ++j) {
        float fj = float(j), xl = -1e30, xr = 1e30;
        edge_row(e0, fj, xl, xr);
        edge_row(e1, fj, xl, xr);
        edge_row(e2, fj, xl, xr);
        edge_row(e3, fj, xl, xr);
        if (five) edge_row(e4, fj, xl, xr);
        uint bits = span_bits8(xl, xr) << (8u * (j & 3u));
        if (j < 4u) m.x |= bits; else m.y |= bits;
    }
    return m;
}

// Mask of the convex quadrilateral q0 q1 q2 q3 (relative to the pixel's lower corner).
uvec2 quad_mask(vec2 q0, vec2 q1, vec2 q2, vec2 q3) {
    float o = polygon_orientation(q0, q1, q2, q3);
    EdgeRows e0 = edge_rows(q0, q1, o);
    return rows_mask(e0, edge_rows(q1, q2, o), edge_rows(q2, q3, o), edge_rows(q3, q0, o), e0, false);
}

// Mask of the convex pentagon p0 .. p4 (a round end's cap, coverage.glsl).
uvec2 pentagon_mask(vec2 p0, vec2 p1, vec2 p2, vec2 p3, vec2 p4) {
    float o = polygon_orientation(p0, p1, p3, p4);
    return rows_mask(edge_rows(p0, p1, o), edge_rows(p1, p2, o), edge_rows(p2, p3, o), edge_rows(p3, p4, o),
                     edge_rows(p4, p0, o), true);
}

// The one sample nearest point p of the pixel (p relative to its lower corner, clamped into it): the
// mask of a fragment too thin to contain a sample, so that it still occludes something and its
// exact area still counts.
uvec2 nearest_sample(vec2 p) {
    ivec2 i = clamp(ivec2(floor(p * 8.0)), ivec2(0), ivec2(7));
    uint bit = 1u << uint(8 * (i.y & 3) + i.x);
    return i.y < 4 ? uvec2(bit, 0u) : uvec2(0u, bit);
}

#endif
