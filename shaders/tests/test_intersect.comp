#version 460
// Shader unit test: runs the engine's ray-triangle and ray-box intersections (intersect.glsl) on a batch of
// cases prepared by tests/gpu/test_shaders.cpp, which compares them with engine/accel/intersect.h.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "intersect.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 0, std430) readonly buffer Cases { vec4 cases[]; };
layout(set = 0, binding = 1, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push {
    uint count;
    uint mode;  // 0: triangle; 1: box, inverse by ray_inverse_direction; 2: box, inverse 1 / d as bvh.glsl does
    uint unused0, unused1;  // (TestPush in test_shaders.cpp is four words)
} pc;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    if (pc.mode == 0u) {
        // origin, direction, v0, v1, v2
        uint b = 5u * i;
        vec3 r = intersect_triangle(cases[b].xyz, cases[b + 1u].xyz, cases[b + 2u].xyz, cases[b + 3u].xyz,
                                    cases[b + 4u].xyz);
        results[i] = vec4(r, 0.0);
    } else {
        // (origin, tmin), (direction, tmax), lo, hi
        uint b = 4u * i;
        vec3 d = cases[b + 1u].xyz;
        vec3 inv_d = pc.mode == 1u ? ray_inverse_direction(d) : 1.0 / d;
        float t = intersect_box(cases[b].xyz, inv_d, cases[b + 2u].xyz, cases[b + 3u].xyz, cases[b].w, cases[b + 1u].w);
        results[i] = vec4(t, 0.0, 0.0, 0.0);
    }
}
