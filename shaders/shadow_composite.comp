#version 460
// Composite scene-and-hair shadow buffer (seed Fig. 13.2c): per texel, the nearer of the hairless
// depth and the hair depth.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 0, std430) readonly buffer Mesh { float mesh_depth[]; };
layout(set = 0, binding = 1, std430) readonly buffer Hair { uint hair_depth[]; };
layout(set = 0, binding = 2, std430) writeonly buffer Composite { float composite[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
    for (uint i = gl_GlobalInvocationID.x; i < pc.count; i += gl_NumWorkGroups.x * FF_LINEAR_GROUP)
        composite[i] = min(mesh_depth[i], uintBitsToFloat(hair_depth[i]));
}
