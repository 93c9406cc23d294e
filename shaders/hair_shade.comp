#version 460
// Strand shading (seed Eq. 13.3) once per drawn point per frame, before the strand pass: each segment
// of the camera's draw list shades its first point (and a tip segment also its last), with the
// tangent averaged over the point's two segments and S_i from the composite shadow buffer (and the
// deep opacity maps). The strand pass interpolates between a segment's two points, however many
// screen bands it is drawn in; points the level of detail dropped are not shaded.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_SHADE_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_SHADE_COLORS, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = FF_B_SHADE_SEGMENTS, std430) readonly buffer Segments { GpuDrawSegment segments[]; };  // the camera's draw list
layout(set = 0, binding = FF_B_SHADE_STRAND_MAT, std430) readonly buffer StrandMat { uint strand_material[]; };
layout(set = 0, binding = FF_B_SHADE_MATERIALS, std430) readonly buffer Materials { GpuHairMaterial materials[]; };
layout(set = 0, binding = FF_B_SHADE_SHADOW, std430) readonly buffer Shadow { float shadow_map[]; };
layout(set = 0, binding = FF_B_SHADE_OPACITY, std430) readonly buffer Opacity { uint dom[]; };
layout(set = 0, binding = FF_B_SHADE_INTENSITY, std430) writeonly buffer Intensity { vec4 intensity[]; };
layout(push_constant) uniform PushBlock { GpuShadePush pc; };  // ff_shared.h

float shadow_texel(uint i) { return shadow_map[i]; }
uint dom_word(uint i) { return dom[i]; }
#define FF_DOM_LOOKUP
#include "hair_shading.glsl"
#include "strand_geometry.glsl"

void main() {
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        GpuDrawSegment seg = segments[s];
        if (!(uintBitsToFloat(seg.v.w) > 0.0)) continue;  // an empty slot
        uint ip, ia, ib, in_;
        draw_points(seg, ip, ia, ib, in_);
        vec3 q = points[ip].xyz, a = points[ia].xyz, b = points[ib].xyz, r = points[in_].xyz;
        GpuHairMaterial m = materials[strand_material[seg.v.y & FF_SEG_STRAND_MASK]];
        intensity[ia] = vec4(shade_hair(a, tangent(q, a, b), colors[ia].rgb, m), 0.0);
        if ((seg.v.y & FF_SEG_TIP) != 0u) intensity[ib] = vec4(shade_hair(b, tangent(a, b, r), colors[ib].rgb, m), 0.0);
    }
}
