#version 460
// Shader unit test: shadow-map projection and PCF (shadow.glsl); compared with C++ re-derivations by
// tests/gpu/test_shaders.cpp.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 0, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 1, std430) readonly buffer ShadowMap { float shadow_map[]; };
layout(set = 0, binding = 2, std430) readonly buffer Cases { vec4 cases[]; };
layout(set = 0, binding = 3, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push {
    uint count;
    uint mode;  // 0: light_project; 1: pcf_weights_1d + pcf_weight; 2: shadow_pcf with lights[0];
                // 3: fast_neg_log and fast_exp_neg; 4: texel_below; 5: texel_line_length
    uint k;     // mode 2: kernel size
    uint unused;  // (TestPush in test_shaders.cpp is four words)
} pc;

float shadow_texel(uint index) { return shadow_map[index]; }
#include "shadow.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec4 c = cases[i];
    if (pc.mode == 0u) {
        // (point, light index)
        results[i] = light_project(lights[uint(c.w)], c.xyz);
    } else if (pc.mode == 1u) {
        // (x, k): first, f, the weights' sum / k, then up to 8 weights (k <= 7)
        uint k = uint(c.y);
        int first;
        float f;
        pcf_weights_1d(c.x, k, first, f);
        float w[8];
        float sum = 0.0;
        for (uint j = 0u; j < 8u; ++j) {
            w[j] = j <= k ? pcf_weight(j, k, f) : 0.0;
            sum += w[j];
        }
        results[3u * i] = vec4(float(first), f, sum / float(k), 0.0);
        results[3u * i + 1u] = vec4(w[0], w[1], w[2], w[3]);
        results[3u * i + 2u] = vec4(w[4], w[5], w[6], w[7]);
    } else if (pc.mode == 4u) {
        // (angle of n, c, lo): the texel's area where dot(n, x) <= c
        results[i] = vec4(texel_below(vec2(cos(c.x), sin(c.x)), c.y, c.zw), 0.0, 0.0, 0.0);
    } else if (pc.mode == 5u) {
        // (a, b): the segment's length inside the texel [0, 1]^2
        vec2 a = c.xy, b = c.zw;
        results[i] = vec4(texel_line_length(a, dom_self_inverse(b - a), length(b - a), vec2(0.0)), 0.0, 0.0, 0.0);
    } else if (pc.mode == 3u) {
        // (x, y): -ln(x), exp(-y)
        results[i] = vec4(fast_neg_log(c.x), fast_exp_neg(c.y), 0.0, 0.0);
    } else {
        // (point, bias)
        results[i] = vec4(shadow_pcf(lights[0], c.xyz, c.w, pc.k), 0.0, 0.0, 0.0);
    }
}
