#version 460
// Resolve pass (seed Eq. 13.5): per pixel, the fragments are sorted by depth and blended back to
// front over the hairless layer B: P_0 = B, P_n = (1 - A_n) P_{n-1} + A_n I_n, in premultiplied
// colour and alpha. The nearest `max_per_pixel` fragments are sorted exactly; farther ones (a list
// longer than the limit) are merged into one layer behind them with the exact total coverage
// 1 - prod(1 - A) and the coverage-weighted mean intensity, and the pixel is counted as overflowed.
// Finally the image is composited over the background (Porter & Duff "over").
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "ff_shared.h"
#include "frame.glsl"

// The per-pixel limit is a specialization constant: the insertion below is a fixed sequence of
// compare-and-swap steps over K slots that the compiler unrolls into registers. (A runtime-sized,
// dynamically indexed array was 4-6x slower on lavapipe, which spills such arrays to memory.)
layout(constant_id = 0) const uint K = 32;

layout(local_size_x = FF_TILE_X, local_size_y = FF_TILE_Y) in;
layout(set = 0, binding = FF_B_RESOLVE_SURF_COLOR, std430) readonly buffer SurfColor { vec4 surface_color[]; };
layout(set = 0, binding = FF_B_RESOLVE_SURF_DEPTH, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = FF_B_RESOLVE_HEADS, std430) readonly buffer Heads { uint heads[]; };
layout(set = 0, binding = FF_B_RESOLVE_NODES, std430) readonly buffer Nodes { GpuFragment nodes[]; };
layout(set = 0, binding = FF_B_RESOLVE_OUT_COLOR, std430) writeonly buffer OutColor { vec4 out_color[]; };
layout(set = 0, binding = FF_B_RESOLVE_OUT_DEPTH, std430) writeonly buffer OutDepth { float out_depth[]; };
layout(set = 0, binding = FF_B_RESOLVE_STATS, std430) buffer Stats { uint stats[]; };
layout(push_constant) uniform PushBlock { GpuResolvePush pc; };  // ff_shared.h

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    GpuCamera cam = frame.camera;
    uint y = px.y + pc.band_y0;
    if (px.x >= cam.size.x || y >= pc.band_y1) return;
    uint pix = y * cam.size.x + px.x;

    const float INF = uintBitsToFloat(0x7f800000u);
    float depth[K];
    uvec2 data[K];
    [[unroll]] for (uint i = 0u; i < K; ++i) {
        depth[i] = INF;
        data[i] = uvec2(0u);
    }
    vec4 bg = frame.background;
    if (pc.method == FF_HAIR_WBOIT) {
        // Weighted blended OIT: colours averaged with depth weights, coverage exact.
        vec3 acc = vec3(0.0);
        float wsum = 0.0, trans = 1.0, near_d = INF;
        uint n = 0u;
        for (uint node = heads[pix]; node != FF_NIL; node = nodes[node].next) {
            if (node >= pc.capacity || n >= pc.capacity) break;
            GpuFragment f = nodes[node];
            n++;
            vec4 I = vec4(unpackHalf2x16(f.rg), unpackHalf2x16(f.ba));
            // McGuire & Bavoil's weight (their Eq. 9) on the distance along the ray.
            float w = clamp(0.03 / (1e-5 + pow(f.depth / 200.0, 4.0)), 1e-2, 3e3);
            acc += w * I.w * I.rgb;
            wsum += w * I.w;
            trans *= 1.0 - I.w;
            near_d = min(near_d, f.depth);
        }
        vec4 P = surface_color[pix];
        if (wsum > 0.0) P = trans * P + (1.0 - trans) * vec4(acc / wsum, 1.0);
        if (n > 0u) atomicMax(stats[pc.stats_offset + FF_STAT_MAX_LIST], n);
        out_color[pix] = vec4(P.rgb + (1.0 - P.a) * bg.rgb * bg.a, P.a + (1.0 - P.a) * bg.a);
        out_depth[pix] = min(surface_depth[pix], near_d);
        return;
    }
    uint total = 0u;
    float tail_t = 1.0;       // transmittance of the merged tail
    vec3 tail_c = vec3(0.0);  // sum of A * I over the tail
    float tail_w = 0.0;       // sum of A over the tail
    for (uint node = heads[pix]; node != FF_NIL; node = nodes[node].next) {
        if (node >= pc.capacity || total >= pc.capacity) break;
        GpuFragment f = nodes[node];
        total++;
        float d = f.depth;
        uvec2 v = uvec2(f.rg, f.ba);
        // Bubble the new fragment into the sorted slots (nearest first); what falls off the end is
        // the farthest of the K + 1 and joins the tail (or is an empty slot). Equal depths (two segments'
        // fragments at their shared joint) are ordered by their colour bits, so that the order, and the
        // blend, do not depend on the order in which the strand pass appended them.
        [[unroll]] for (uint i = 0u; i < K; ++i) {
            bool nearer = d < depth[i] || (d == depth[i] && (v.x < data[i].x || (v.x == data[i].x && v.y < data[i].y)));
            float td = depth[i];
            uvec2 tv = data[i];
            depth[i] = nearer ? d : td;
            data[i] = nearer ? v : tv;
            d = nearer ? td : d;
            v = nearer ? tv : v;
        }
        if (d < INF && pc.method != FF_HAIR_ZBUFFER) {  // the z-buffer keeps only the nearest
            vec4 E = vec4(unpackHalf2x16(v.x), unpackHalf2x16(v.y));
            tail_t *= 1.0 - E.w;
            tail_c += E.w * E.rgb;
            tail_w += E.w;
        }
    }

    vec4 P = surface_color[pix];
    if (tail_w > 0.0) {
        float A = 1.0 - tail_t;
        P = (1.0 - A) * P + A * vec4(tail_c / tail_w, 1.0);
        atomicAdd(stats[pc.stats_offset + FF_STAT_PIXEL_OVERFLOW], 1u);
    }
    [[unroll]] for (int i = int(K) - 1; i >= 0; --i) {
        if (depth[i] < INF) {
            vec4 I = vec4(unpackHalf2x16(data[i].x), unpackHalf2x16(data[i].y));
            P = (1.0 - I.w) * P + I.w * vec4(I.rgb, 1.0);
        }
    }
    if (total > 0u) atomicMax(stats[pc.stats_offset + FF_STAT_MAX_LIST], total);
    out_color[pix] = vec4(P.rgb + (1.0 - P.a) * bg.rgb * bg.a, P.a + (1.0 - P.a) * bg.a);
    // Unsorted keys are submission ranks, not distances.
    out_depth[pix] = pc.method == FF_HAIR_UNSORTED ? surface_depth[pix] : min(surface_depth[pix], depth[0]);
}
