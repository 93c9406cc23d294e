#version 460
// Shader unit test: closest-hit traversal (bvh.glsl) of a CPU-built BVH, one ray per thread; compared with
// bvh_closest_hit / brute_force_closest_hit by tests/gpu/test_shaders.cpp.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 0, std430) readonly buffer Nodes { GpuBvhNode bvh_nodes[]; };
layout(set = 0, binding = 1, std430) readonly buffer Prims { uint bvh_prims[]; };
layout(set = 0, binding = 2, std430) readonly buffer TriPos { vec4 tri_pos[]; };
layout(set = 0, binding = 3, std430) readonly buffer Rays { vec4 rays[]; };  // (origin, tmin), (dir, tmax)
layout(set = 0, binding = 4, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push {
    uint count;
    uint node_count;  // a correct traversal visits each node at most once
    uint any_hit;
    uint unused;  // (TestPush in test_shaders.cpp is four words)
} pc;

// Watchdog: a broken traversal that never terminates would hang lavapipe (and the test binary) forever.
// Every iteration of bvh_trace's loop is counted; past node_count iterations the loop is cut short and
// the ray reported as a runaway instead. bvh.glsl itself is included unchanged. (Set in main: glslang's
// -gVS emits invalid debug info for a global with an initializer here.)
uint ff_steps;
#define while(cond) for (; (cond) && ff_steps++ < pc.node_count;)
#include "bvh.glsl"
#undef while

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    ff_steps = 0u;
    vec4 o = rays[2u * i], d = rays[2u * i + 1u];
    Hit h = bvh_trace(o.xyz, d.xyz, o.w, d.w, pc.any_hit != 0u);
    results[2u * i] = vec4(h.t, uintBitsToFloat(h.prim), h.uv);
    results[2u * i + 1u] = vec4(ff_steps > pc.node_count ? 1.0 : 0.0, float(ff_steps), 0.0, 0.0);
}
