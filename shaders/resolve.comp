#version 460
// Resolve pass (seed Eq. 13.5): per pixel, the fragments are sorted by depth and blended back to
// front over the hairless layer B: P_0 = B, P_n = (1 - A_n) P_{n-1} + A_n I_n, in premultiplied
// colour and alpha. The nearest `max_per_pixel` fragments are sorted exactly; farther ones (a list
// longer than the limit) are merged into one layer behind them with the exact total coverage
// 1 - prod(1 - A) and the coverage-weighted mean intensity, and the pixel is counted as overflowed.
// Finally the image is composited over the background (Porter & Duff "over").
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

#define FF_RESOLVE_MAX 256

layout(local_size_x = FF_TILE_X, local_size_y = FF_TILE_Y) in;
layout(set = 0, binding = 1, std430) readonly buffer SurfColor { vec4 surface_color[]; };
layout(set = 0, binding = 2, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = 3, std430) readonly buffer Heads { uint heads[]; };
layout(set = 0, binding = 4, std430) readonly buffer Nodes { GpuFragment nodes[]; };
layout(set = 0, binding = 5, std430) writeonly buffer OutColor { vec4 out_color[]; };
layout(set = 0, binding = 6, std430) writeonly buffer OutDepth { float out_depth[]; };
layout(set = 0, binding = 7, std430) buffer Stats { uint stats[]; };
layout(push_constant) uniform Push {
    uint band_y0;
    uint band_y1;
    uint max_per_pixel;
    uint stats_offset;
} pc;

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    GpuCamera cam = frame.camera;
    uint y = px.y + pc.band_y0;
    if (px.x >= cam.size.x || y >= pc.band_y1) return;
    uint pix = y * cam.size.x + px.x;

    float depth[FF_RESOLVE_MAX];
    uvec2 data[FF_RESOLVE_MAX];
    uint k = min(pc.max_per_pixel, uint(FF_RESOLVE_MAX));
    uint n = 0u, total = 0u;
    float tail_t = 1.0;     // transmittance of the merged tail
    vec3 tail_c = vec3(0.0);  // sum of A * I over the tail
    float tail_w = 0.0;     // sum of A over the tail
    for (uint node = heads[pix]; node != FF_NIL; node = nodes[node].next) {
        GpuFragment f = nodes[node];
        total++;
        float d = f.depth;
        uvec2 v = uvec2(f.rg, f.ba);
        if (n == k) {
            if (k == 0u || d >= depth[k - 1u]) {
                vec4 I = vec4(unpackHalf2x16(v.x), unpackHalf2x16(v.y));
                tail_t *= 1.0 - I.w;
                tail_c += I.w * I.rgb;
                tail_w += I.w;
                continue;
            }
            // Evict the farthest kept fragment into the tail.
            vec4 E = vec4(unpackHalf2x16(data[k - 1u].x), unpackHalf2x16(data[k - 1u].y));
            tail_t *= 1.0 - E.w;
            tail_c += E.w * E.rgb;
            tail_w += E.w;
            n--;
        }
        uint i = n;
        while (i > 0u && depth[i - 1u] > d) {
            depth[i] = depth[i - 1u];
            data[i] = data[i - 1u];
            i--;
        }
        depth[i] = d;
        data[i] = v;
        n++;
    }

    vec4 P = surface_color[pix];
    if (tail_w > 0.0) {
        float A = 1.0 - tail_t;
        P = (1.0 - A) * P + A * vec4(tail_c / tail_w, 1.0);
        atomicAdd(stats[pc.stats_offset + FF_STAT_PIXEL_OVERFLOW], 1u);
    }
    for (uint i = n; i > 0u; --i) {
        vec4 I = vec4(unpackHalf2x16(data[i - 1u].x), unpackHalf2x16(data[i - 1u].y));
        P = (1.0 - I.w) * P + I.w * vec4(I.rgb, 1.0);
    }
    if (total > 0u) atomicMax(stats[pc.stats_offset + FF_STAT_MAX_LIST], total);
    vec4 bg = frame.background;
    out_color[pix] = vec4(P.rgb + (1.0 - P.a) * bg.rgb * bg.a, P.a + (1.0 - P.a) * bg.a);
    out_depth[pix] = n > 0u ? min(surface_depth[pix], depth[0]) : surface_depth[pix];
}
