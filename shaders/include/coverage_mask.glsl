// Sub-pixel coverage masks for the A-buffer (Carpenter 1984): which of a pixel's 8 x 8 samples lie in
// a convex polygon. Sample (i, j) sits at ((i + 0.5) / 8, (j + 0.5) / 8) of the pixel and is bit
// 8 j + i of the mask (x: bits of word 0 for rows 0-3, of word 1 for rows 4-7). A polygon is cut
// into one span per sample row by its edges' half planes; no per-lane arrays (lavapipe runs those
// through memory).
#ifndef FF_COVERAGE_MASK_GLSL
#define FF_COVERAGE_MASK_GLSL

// Narrows the span [xl, xr] of row y to the inside of edge p -> q of a polygon of orientation o (+1:
// counter-clockwise in pixel coordinates, -1: clockwise).
void edge_span(vec2 p, vec2 q, float o, float y, inout float xl, inout float xr) {
    vec2 d = q - p;
    float g = o * d.y;
    if (g == 0.0) {
        if (o * d.x * (y - p.y) < 0.0) xl = 1e30;  // the whole row is outside this edge
        return;
    }
    float x = p.x + (y - p.y) * (d.x / d.y);
    if (g > 0.0)
        xr = min(xr, x);
    else
        xl = max(xl, x);
}

// Row byte: the samples of a row whose x lies in [xl, xr].
uint span_bits(float xl, float xr) {
    // The clamped, integral sample indices are converted by adding 2^23 and reading the low mantissa bits:
    // lavapipe converts float to int one lane at a time, a float add is one vector instruction.
    const float MAGIC = 8388608.0;  // 2^23: the ulp is 1
    uint l = floatBitsToUint(clamp(ceil(xl * 8.0 - 0.5), 0.0, 8.0) + MAGIC) & 0xfu;        // first sample: 0..8
    uint h1 = floatBitsToUint(clamp(floor(xr * 8.0 - 0.5), -1.0, 7.0) + (MAGIC + 1.0)) & 0xfu;  // last + 1: 0..8
    return l < h1 ? (0xffu >> (8u - h1)) & (0xffu << l) : 0u;
}

float polygon_orientation(vec2 a, vec2 b, vec2 c, vec2 d) {
    vec2 ac = c - a, bd = d - b;
    return ac.x * bd.y - ac.y * bd.x >= 0.0 ? 1.0 : -1.0;  // twice the signed area of a quadrilateral
}

// Mask of the convex pentagon p0 .. p4 (a round end's cap, coverage.glsl; a quadrilateral repeats a
// vertex: a zero-length edge constrains nothing).
uvec2 pentagon_mask(vec2 p0, vec2 p1, vec2 p2, vec2 p3, vec2 p4) {
    float o = polygon_orientation(p0, p1, p3, p4);
    uvec2 m = uvec2(0u);
    for (uint j = 0u; j < 8u; ++j) {
        float y = (float(j) + 0.5) * 0.125, xl = -1e30, xr = 1e30;
        edge_span(p0, p1, o, y, xl, xr);
        edge_span(p1, p2, o, y, xl, xr);
        edge_span(p2, p3, o, y, xl, xr);
        edge_span(p3, p4, o, y, xl, xr);
        edge_span(p4, p0, o, y, xl, xr);
        uint bits = span_bits(xl, xr) << (8u * (j & 3u));
        if (j < 4u) m.x |= bits; else m.y |= bits;
    }
    return m;
}

// Mask of the convex quadrilateral q0 q1 q2 q3 (relative to the pixel's lower corner).
uvec2 quad_mask(vec2 q0, vec2 q1, vec2 q2, vec2 q3) { return pentagon_mask(q0, q1, q2, q3, q3); }

// The one sample nearest point p of the pixel (p relative to its lower corner, clamped into it): the
// mask of a fragment too thin to contain a sample, so that it still occludes something and its
// exact area still counts.
uvec2 nearest_sample(vec2 p) {
    ivec2 i = clamp(ivec2(floor(p * 8.0)), ivec2(0), ivec2(7));
    uint bit = 1u << uint(8 * (i.y & 3) + i.x);
    return i.y < 4 ? uvec2(bit, 0u) : uvec2(0u, bit);
}

#endif
