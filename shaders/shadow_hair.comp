#version 460
// Hair depth map from a light (seed Fig. 13.2b): every segment drawn as a line into the light's map,
// one thread per segment, nearest depth kept with atomicMin on the float bits (depths are >= 0, so
// their bit patterns order like the floats). A strand thinner than a texel marks the texels its
// centre line crosses; a thicker one also the texels within its half width.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 1, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = 2, std430) readonly buffer Segments { uvec2 segments[]; };
layout(set = 0, binding = 3, std430) buffer Hair { uint hair_depth[]; };
layout(push_constant) uniform Push { uint light; uint segment_count; } pc;

float shadow_texel(uint i) { return 0.0; }
#include "shadow.glsl"

void draw_segment(uint s) {
    GpuLight L = frame.lights[pc.light];
    uint res = L.shadow.y;
    uvec2 seg = segments[s];
    vec4 a = points[seg.x], b = points[seg.x + 1u];
    vec4 qa = light_project(L, a.xyz), qb = light_project(L, b.xyz);
    if (qa.w <= L.depth.x && qb.w <= L.depth.x) return;  // behind a spot light
    // Clip to the near plane so the perspective divide stays finite.
    if (qa.w <= L.depth.x || qb.w <= L.depth.x) {
        float t = (L.depth.x * 1.0001 - qa.w) / (qb.w - qa.w);
        vec3 c = mix(a.xyz, b.xyz, t);
        if (qa.w <= L.depth.x) { qa = light_project(L, c); a.xyz = c; }
        else { qb = light_project(L, c); b.xyz = c; }
    }
    vec2 ta = (qa.xy * 0.5 + 0.5) * float(res);
    vec2 tb = (qb.xy * 0.5 + 0.5) * float(res);
    // Half width in texels (at the nearer end), at most a few texels either side.
    float half_w = 0.5 * max(a.w, b.w) / light_texel_size(L, max(min(qa.w, qb.w), 1e-6));
    int r = int(min(floor(half_w), 4.0));
    float len = max(abs(tb.x - ta.x), abs(tb.y - ta.y));
    vec2 dir2 = tb - ta;
    vec2 across = dot(dir2, dir2) > 0.0 ? normalize(vec2(-dir2.y, dir2.x)) : vec2(1.0, 0.0);
    uint steps = uint(min(ceil(len * 2.0), 8192.0)) + 1u;
    int last_x = -1000000, last_y = -1000000;
    for (uint i = 0u; i <= steps; ++i) {
        float t = float(i) / float(steps);
        vec2 p = mix(ta, tb, t);
        int x = int(floor(p.x)), y = int(floor(p.y));
        if (x == last_x && y == last_y) continue;
        last_x = x;
        last_y = y;
        // Light-space depth at this point of the line: linear for an orthographic map, 1/z linear
        // in the map for a perspective one.
        float z = uint(L.origin.w) == FF_LIGHT_SPOT ? 1.0 / mix(1.0 / qa.w, 1.0 / qb.w, t) : mix(qa.w, qb.w, t);
        float d = max((z - L.depth.x) / (L.depth.y - L.depth.x), 0.0);
        uint bits = floatBitsToUint(d);
        // A strand wider than a texel is widened across the line only: spreading along it would put
        // its own nearer depths onto the texels a lit strand reads (self-shadowing).
        for (int k = -r; k <= r; ++k) {
            vec2 q = p + float(k) * across;
            int tx = int(floor(q.x)), ty = int(floor(q.y));
            if (tx < 0 || ty < 0 || tx >= int(res) || ty >= int(res)) continue;
            uint at = L.shadow.x + uint(ty) * res + uint(tx);
            // Dense hair hits the same texels many times: a plain read skips most atomics.
            if (hair_depth[at] > bits) atomicMin(hair_depth[at], bits);
        }
    }
}

void main() {
    // Grid-stride loop: dispatches are capped at 65535 groups.
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP)
        draw_segment(s);
}
