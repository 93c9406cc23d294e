#version 460
// Hairless depth map from a light (seed Fig. 13.2a): triangles rasterized by the fixed-function
// pipeline (large triangles are what it is good at). Vertices come straight from the triangle buffer.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

layout(set = 0, binding = FF_B_SHADOW_MESH_TRI_POS, std430) readonly buffer TriPos { vec4 tri_pos[]; };
layout(push_constant) uniform PushBlock { GpuShadowMeshPush pc; };  // ff_shared.h
layout(location = 0) out float v_depth;

void main() {
    GpuLight L = frame.lights[pc.light];
    vec3 rel = tri_pos[gl_VertexIndex].xyz - L.origin.xyz;
    float x = dot(rel, L.axis_x.xyz) * L.axis_x.w;
    float y = dot(rel, L.axis_y.xyz) * L.axis_y.w;
    float z = dot(rel, L.direction.xyz);
    float d = (z - L.depth.x) / (L.depth.y - L.depth.x);
    v_depth = d;  // linear normalized depth, interpolated perspective-correctly
    if (uint(L.origin.w) == FF_LIGHT_SPOT)
        gl_Position = vec4(x, y, d * z, z);  // clip: 0 <= d <= 1 after the divide
    else
        gl_Position = vec4(x, y, d, 1.0);
}
