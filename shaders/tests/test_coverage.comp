#version 460
// Shader unit test: strand footprints and their exact pixel coverage (coverage.glsl), compared with a
// polygon-clipping reference by tests/gpu/test_shaders.cpp; and the integer helpers that avoid
// lavapipe's per-lane float-to-int conversions (floor_int, coverage_mask.glsl's span_bits); and the 8 x 8
// sample masks of a footprint's quad and caps (coverage_mask.glsl).
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "coverage.glsl"
#include "coverage_mask.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
// 6 vec4 per case, see main(); results use the explicit layout of mode 0.
layout(set = 0, binding = 0, std430) readonly buffer Cases { vec4 cases[]; };
layout(set = 0, binding = 1, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push {
    uint count;
    uint mode;  // 0: explicit footprint; 1: segment_footprint; 2: edge_integral; 3: floor_int, span_bits; 4: masks
    uint unused0, unused1;  // (TestPush in test_shaders.cpp is four words)
} pc;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    uint b = 6u * i;
    if (pc.mode == 3u) {
        // (v, xl, xr): floor_int(v) and the row byte of the span [xl, xr]
        vec4 c = cases[b];
        ivec2 f = floor_int(c.xy);
        results[b] = vec4(float(f.x), float(f.y), float(span_bits(c.z, c.w)), 0.0);
        return;
    }
    if (pc.mode == 2u) {
        // (a, b): the edge both ways (the sign must flip)
        vec4 c = cases[b];
        results[b] = vec4(edge_integral(c.xy, c.zw), edge_integral(c.zw, c.xy), 0.0, 0.0);
        return;
    }
    Footprint f;
    vec2 pixel;
    if (pc.mode == 0u || pc.mode == 4u) {
        // (q0, q1), (q2, q3), (c0[0], c0[1]), (c0[2], c1[0]), (c1[1], c1[2]), (cap0, cap1, pixel)
        f.q0 = cases[b].xy;
        f.q1 = cases[b].zw;
        f.q2 = cases[b + 1u].xy;
        f.q3 = cases[b + 1u].zw;
        f.c00 = cases[b + 2u].xy;
        f.c01 = cases[b + 2u].zw;
        f.c02 = cases[b + 3u].xy;
        f.c10 = cases[b + 3u].zw;
        f.c11 = cases[b + 4u].xy;
        f.c12 = cases[b + 4u].zw;
        f.cap0 = cases[b + 5u].x != 0.0;
        f.cap1 = cases[b + 5u].y != 0.0;
        pixel = cases[b + 5u].zw;
    } else {
        // (s0, s1), (n0, n1), (m0, m1, h0, h1), (cap0, cap1, pixel)
        vec4 s = cases[b], n = cases[b + 1u], m = cases[b + 2u], c = cases[b + 3u];
        f = segment_footprint(s.xy, s.zw, n.xy, m.x, n.zw, m.y, m.z, m.w, c.x, c.y);
        pixel = c.zw;
    }
    if (pc.mode == 4u) {
        // The masks of the quad and of both caps (built whether or not the footprint has them), relative to
        // the pixel, as 16-bit halves (exact in a float): quad, root cap, tip cap.
        vec2 p = pixel;
        uvec2 mq = quad_mask(f.q0 - p, f.q1 - p, f.q2 - p, f.q3 - p);
        uvec2 m0 = pentagon_mask(f.q3 - p, f.c00 - p, f.c01 - p, f.c02 - p, f.q0 - p);
        uvec2 m1 = pentagon_mask(f.q1 - p, f.c10 - p, f.c11 - p, f.c12 - p, f.q2 - p);
        results[b] = vec4(uvec4(mq.x & 0xffffu, mq.x >> 16u, mq.y & 0xffffu, mq.y >> 16u));
        results[b + 1u] = vec4(uvec4(m0.x & 0xffffu, m0.x >> 16u, m0.y & 0xffffu, m0.y >> 16u));
        results[b + 2u] = vec4(uvec4(m1.x & 0xffffu, m1.x >> 16u, m1.y & 0xffffu, m1.y >> 16u));
        return;
    }
    results[b] = vec4(f.q0, f.q1);
    results[b + 1u] = vec4(f.q2, f.q3);
    results[b + 2u] = vec4(f.c00, f.c01);
    results[b + 3u] = vec4(f.c02, f.c10);
    results[b + 4u] = vec4(f.c11, f.c12);
    results[b + 5u] = vec4(f.cap0 ? 1.0 : 0.0, f.cap1 ? 1.0 : 0.0, footprint_coverage(f, pixel), 0.0);
}
