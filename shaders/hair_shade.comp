#version 460
// Strand shading (seed Eq. 13.3) once per point per frame, before the strand pass: each segment
// shades its first point (and a tip segment also its last), with the tangent averaged over the
// point's two segments and S_i from the composite shadow buffer (and the deep opacity maps). The
// strand pass interpolates between a segment's two points, however many screen bands it is drawn in.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = 1, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = 2, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = 3, std430) readonly buffer Segments { uvec2 segments[]; };
layout(set = 0, binding = 4, std430) readonly buffer StrandMat { uint strand_material[]; };
layout(set = 0, binding = 5, std430) readonly buffer Materials { GpuHairMaterial materials[]; };
layout(set = 0, binding = 6, std430) readonly buffer Shadow { float shadow_map[]; };
layout(set = 0, binding = 7, std430) readonly buffer HairDepth { uint hair_depth[]; };
layout(set = 0, binding = 8, std430) readonly buffer Opacity { uint dom[]; };
layout(set = 0, binding = 9, std430) writeonly buffer Intensity { vec4 intensity[]; };
layout(push_constant) uniform Push { uint segment_count; } pc;

float shadow_texel(uint i) { return shadow_map[i]; }
uint hair_nearest_bits(uint i) { return hair_depth[i]; }
uint dom_sigma(uint i) { return dom[i]; }
#define FF_DOM_LOOKUP
#include "hair_shading.glsl"
#include "strand_geometry.glsl"

void main() {
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        uvec2 seg = segments[s];
        vec3 p0 = points[seg.x].xyz, p1 = points[seg.x + 1u].xyz;
        vec3 d = p1 - p0;
        vec3 t = dot(d, d) > 0.0 ? normalize(d) : vec3(0.0, 1.0, 0.0);
        vec3 tan0, tan1;
        segment_tangents(seg, t, tan0, tan1);
        GpuHairMaterial m = materials[strand_material[seg.y & FF_SEG_STRAND_MASK]];
        intensity[seg.x] = vec4(shade_hair(p0, tan0, colors[seg.x].rgb, m), 0.0);
        if ((seg.y & FF_SEG_TIP) != 0u) intensity[seg.x + 1u] = vec4(shade_hair(p1, tan1, colors[seg.x + 1u].rgb, m), 0.0);
    }
}
