#version 460
// Hair in the light's view, one thread per segment, the segment walked as a line in the map.
//  mode FF_HAIR_MAP_DEPTH: the hair depth map (seed Fig. 13.2b): nearest depth per texel, by
//    atomicMin on the float bits (depths are >= 0, so their bit patterns order like the floats).
//    A strand thinner than a texel marks the texels its centre line crosses; a wider one the
//    texels across its width too (across only: spreading along it would put its own nearer
//    depths onto the texels a lit strand reads).
//  mode FF_HAIR_MAP_OPACITY: deep opacity maps (Yuksel & Keyser 2008). Each texel the segment
//    crosses receives the optical depth -ln(1 - c) of the segment's coverage c of that texel
//    (its width times its length inside the texel, over the texel's area, times its opacity),
//    into the layer its depth falls in, counted from the texel's nearest hair depth. Optical depth
//    adds where transmittance multiplies; it is stored in fixed point (FF_DOM_SCALE) for uint atomics.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 1, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = 2, std430) readonly buffer Segments { uvec2 segments[]; };
layout(set = 0, binding = 3, std430) buffer Hair { uint hair_depth[]; };
layout(set = 0, binding = 4, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = 5, std430) buffer Opacity { uint dom[]; };
layout(push_constant) uniform Push { uint light; uint segment_count; uint mode; } pc;

float shadow_texel(uint i) { return 0.0; }
#include "shadow.glsl"

void deposit(GpuLight L, uint res, ivec2 t, float d, float coverage) {
    if (t.x < 0 || t.y < 0 || t.x >= int(res) || t.y >= int(res) || coverage <= 0.0) return;
    uint texel = uint(t.y) * res + uint(t.x);
    uint at = L.shadow.x + texel;
    uint bits = floatBitsToUint(d);
    if (pc.mode == FF_HAIR_MAP_DEPTH) {
        // Dense hair hits the same texels many times: a plain read skips most atomics.
        if (hair_depth[at] > bits) atomicMin(hair_depth[at], bits);
        return;
    }
    uint layers = frame.shadow_mode.y;
    float d0 = uintBitsToFloat(hair_depth[at]);
    float x = (d - d0) / dom_spacing(L);
    uint k = uint(clamp(floor(x), 0.0, float(layers - 1u)));
    float sigma = -log(1.0 - min(coverage, 0.999));
    atomicAdd(dom[(pc.light * layers + k) * res * res + texel], uint(sigma * FF_DOM_SCALE + 0.5));
}

void draw_segment(uint s) {
    GpuLight L = frame.lights[pc.light];
    uint res = L.shadow.y;
    uvec2 seg = segments[s];
    vec4 a = points[seg.x], b = points[seg.x + 1u];
    float opacity = 0.5 * (colors[seg.x].a + colors[seg.x + 1u].a);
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
    // Width in texels (at the nearer end). It spans m texels across the line (m = 1 when thinner
    // than a texel), each covered w / m of its width: the deposited area is exactly w x length.
    float w = 0.5 * (a.w + b.w) / light_texel_size(L, max(min(qa.w, qb.w), 1e-6));
    int m = int(clamp(ceil(w), 1.0, 9.0));
    float w_each = min(w / float(m), 1.0);
    vec2 dir2 = tb - ta;
    float line_len = length(dir2);
    vec2 across = line_len > 0.0 ? vec2(-dir2.y, dir2.x) / line_len : vec2(1.0, 0.0);
    float len = max(abs(dir2.x), abs(dir2.y));
    uint steps = uint(min(ceil(len * 2.0), 8192.0)) + 1u;
    float step_len = line_len / float(steps);
    bool spot = uint(L.origin.w) == FF_LIGHT_SPOT;
    // Walk the line; a run of steps inside one texel deposits once when the walk leaves it.
    ivec2 run_texel = ivec2(-1000000);
    float run_len = 0.0, run_d = 0.0;
    for (uint i = 0u; i <= steps + 1u; ++i) {
        bool done = i > steps;
        float t = min(float(i) / float(steps), 1.0);
        vec2 p = mix(ta, tb, t);
        ivec2 texel = ivec2(floor(p));
        if (!done && texel == run_texel) {
            run_len += step_len;
            continue;
        }
        if (run_texel.x != -1000000) {
            // Deposit the finished run, across the strand's width.
            for (int k = 0; k < m; ++k) {
                vec2 off = (float(k) - 0.5 * float(m - 1)) * across;
                ivec2 tk = ivec2(floor(vec2(run_texel) + 0.5 + off));
                float cov = pc.mode == FF_HAIR_MAP_DEPTH ? 1.0 : w_each * max(run_len, 1e-3) * opacity;
                deposit(L, res, tk, run_d, cov);
            }
        }
        if (done) break;
        // Light-space depth at this point of the line: linear for an orthographic map, 1/z linear
        // in the map for a perspective one.
        float z = spot ? 1.0 / mix(1.0 / qa.w, 1.0 / qb.w, t) : mix(qa.w, qb.w, t);
        run_texel = texel;
        run_len = i == 0u || i == steps ? 0.5 * step_len : step_len;
        run_d = max((z - L.depth.x) / (L.depth.y - L.depth.x), 0.0);
    }
}

void main() {
    // Grid-stride loop: dispatches are capped at 65535 groups.
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP)
        draw_segment(s);
}
