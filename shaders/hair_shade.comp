#version 460
// Strand shading (seed Eq. 13.3) once per drawn point per frame, before the strand pass: each segment
// of the camera's draw list shades its first point (and a tip segment also its last), with the
// tangent averaged over the point's two segments and S_i from the composite shadow buffer (and the
// deep opacity maps). The strand pass interpolates between a segment's two points, however many
// screen bands it is drawn in; points the level of detail dropped are not shaded.
// A tip's last point is shaded in a second run, from a queue of the tip segments: lavapipe runs a branch for a
// SIMD chunk of 8 invocations whenever one of them takes it, and a tip in about every fourth chunk cost a third
// of the pass when each segment shaded its own.
// The lit fractions S_i (the shadow lookups, most of the pass's cost) are kept per point in the lit buffer while the
// shadow buffers are kept (ff_shared.h FF_LIT_TAG): a frame after the first looks up only the points whose tangent
// the level of detail changed. A reused S_i is the stored float, so a frame is the same whether or not it reused them.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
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
layout(set = 0, binding = FF_B_SHADE_TIPS, std430) buffer Tips { uint tips[]; };  // FF_TIPS_*
layout(set = 0, binding = FF_B_SHADE_LIT, std430) buffer Lit { uint lit[]; };  // FF_LIT_*: tags, then S_i per light
layout(set = 0, binding = FF_B_SHADE_TILE_SETS, std430) readonly buffer TileSets { uint tile_sets[]; };  // strand_bin.comp
layout(push_constant) uniform PushBlock { GpuShadePush pc; };  // ff_shared.h

float shadow_texel(uint i) { return shadow_map[i]; }
uint dom_word(uint i) { return dom[i]; }
#define FF_DOM_LOOKUP
#include "hair_shading.glsl"
#include "strand_geometry.glsl"

void main() {
    const bool first = pc.mode == FF_SHADE_FIRST_POINTS;
    const uint n = first ? pc.segment_count : min(tips[FF_TIPS_COUNT], pc.tip_capacity);
    for (uint j = gl_GlobalInvocationID.x; j < n; j += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        uint s = first ? j : tips[FF_TIPS_LIST + j];
        GpuDrawSegment seg = segments[s];
        if (!(uintBitsToFloat(seg.v.w) > 0.0)) continue;  // an empty slot
        // Binned only: the segment's first point is read by its fragments and by those of the segment before it along
        // the strand (the slot before: a draw list keeps a strand's segments in order), a tip's last point by its own.
        bool binned = true, needed = true;
        if (pc.binned_only != 0u) {
            binned = tile_sets[s] != FF_TILE_SET_NONE;
            needed = !first || binned || ((seg.v.y & FF_SEG_ROOT) == 0u && tile_sets[s - 1u] != FF_TILE_SET_NONE);
        }
        if (!needed) continue;
        if (first && binned && (seg.v.y & FF_SEG_TIP) != 0u) {
            uint slot = atomicAdd(tips[FF_TIPS_COUNT], 1u);
            if (slot < pc.tip_capacity) tips[FF_TIPS_LIST + slot] = s;
        }
        uint ip, ia, ib, in_;
        draw_points(seg, ip, ia, ib, in_);
        vec3 q = points[ip].xyz, a = points[ia].xyz, b = points[ib].xyz, r = points[in_].xyz;
        GpuHairMaterial m = materials[strand_material[seg.v.y & FF_SEG_STRAND_MASK]];
        // The first run shades the segment's first point, the second a tip's last.
        uint i = first ? ia : ib;
        vec3 p = first ? a : b, t = first ? tangent(q, a, b) : tangent(a, b, r);
        uint tag = FF_LIT_TAG(pc.generation, first ? ia - ip : ib - ia, first ? ib - ia : in_ - ib);
        bool kept = pc.generation != 0u && lit[i] == tag;
        vec4 col = colors[i];
        HairPoint h = HairPoint(first ? q : a, p, first ? b : r, t, points[i].w, col.a, seg.v.y & FF_SEG_STRAND_MASK);
        vec3 e = normalize(frame.camera.eye.xyz - p), kd = col.rgb;
        vec3 c = m.ambient.rgb;
        if (kept) {
            for (uint li = 0u; li < frame.counts.x; ++li) {
                float s = uintBitsToFloat(lit[pc.point_count * (1u + li) + i]);
                if (s > 0.0) c += s * frame.lights[li].radiance.rgb * hair_reflectance(frame.lights[li], p, t, e, kd, m);
            }
        } else {
            for (uint li = 0u; li < frame.counts.x; ++li) {
                GpuLight L = frame.lights[li];
                float s = hair_lit_fraction(L, li, h, pc.thin_px);
                if (pc.generation != 0u) lit[pc.point_count * (1u + li) + i] = floatBitsToUint(s);
                if (s > 0.0) c += s * L.radiance.rgb * hair_reflectance(L, p, t, e, kd, m);
            }
            if (pc.generation != 0u) lit[i] = tag;
        }
        // Counted per subgroup: an atomic for the points shaded, and one for those looked up where any was.
        uint relit = subgroupBallotBitCount(subgroupBallot(!kept)), shaded = subgroupBallotBitCount(subgroupBallot(true));
        if (relit > 0u && subgroupElect()) atomicAdd(tips[FF_TIPS_RELIT], relit);
        if (subgroupElect()) atomicAdd(tips[FF_TIPS_SHADED], shaded);
        intensity[i] = vec4(c, col.a);  // with the opacity, which the tile pass then reads in the same load
    }
}
