#version 460
// Shader unit test: Kajiya-Kay reflectance (kajiya_kay.glsl) on a batch of cases; compared with
// engine/render/shading_reference.h by tests/gpu/test_shaders.cpp.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "kajiya_kay.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 0, std430) readonly buffer Cases { vec4 cases[]; };  // t, l, e, (Kd, n), (Ks, psi)
layout(set = 0, binding = 1, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push { uint count, unused0, unused1, unused2; } pc;  // TestPush (test_shaders.cpp)

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    uint b = 5u * i;
    vec4 kd = cases[b + 3u], ks = cases[b + 4u];
    results[i] = vec4(kajiya_kay(cases[b].xyz, cases[b + 1u].xyz, cases[b + 2u].xyz, kd.rgb, ks.rgb, kd.w, ks.w), 0.0);
}
