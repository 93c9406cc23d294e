#version 460
// Composite scene-and-hair shadow buffer (seed Fig. 13.2c): per texel, the nearer of the hairless
// depth and the hair depth (mode FF_HAIR_SHADOWS_BINARY; both maps share one projection). With deep
// opacity maps (FF_HAIR_SHADOWS_DOM) the composite is the hairless map alone (copied by the caller:
// hair shadows come from the layers), and each hair texel's record gets its nearest hair depth as
// float bits and its layers become running sums of optical depth, so a lookup reads one record,
// two of its layers.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_COMPOSITE_MESH, std430) readonly buffer Mesh { float mesh_depth[]; };
layout(set = 0, binding = FF_B_COMPOSITE_HAIR, std430) readonly buffer Hair { uint hair_depth[]; };
layout(set = 0, binding = FF_B_COMPOSITE_COMPOSITE, std430) writeonly buffer Composite { float composite[]; };
layout(set = 0, binding = FF_B_COMPOSITE_OPACITY, std430) buffer Opacity { uint dom[]; };
layout(push_constant) uniform PushBlock { GpuCompositePush pc; };  // ff_shared.h
void main() {
    for (uint i = gl_GlobalInvocationID.x; i < pc.count; i += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        if (pc.mode != FF_HAIR_SHADOWS_DOM) {
            composite[i] = min(mesh_depth[i], uintBitsToFloat(hair_depth[i]));
            continue;
        }
        uint at = i * FF_DOM_RECORD(pc.layers);
        uint nearest = dom[at];  // complemented float bits; 0: no hair (ff_shared.h)
        dom[at] = nearest == 0u ? floatBitsToUint(FF_SHADOW_EMPTY) : ~nearest;
        uint sum = 0u;
        for (uint l = 1u; l <= pc.layers; ++l) {
            sum += dom[at + l];
            dom[at + l] = sum;
        }
    }
}
