#version 460
// Level of detail for the camera's view: one thread per strand builds the view's draw list,
// modelling no more than the view needs (README "Level of detail"):
//  - culling: a strand whose projected points (widened by its width) all lie outside the view costs
//    nothing;
//  - stochastic thinning (thinning.glsl): a strand projected thinner than `lod_px` is kept with
//    probability f = width / lod_px and widened by 1 / f, so expected coverage and colour are
//    preserved; strands leave one at a time as the view recedes rather than all at once;
//  - polyline simplification: interior points are dropped while every dropped point stays within
//    lod_px / 2 of the simplified line in the view.
// Strands crossing the near plane are kept whole. (The deep opacity maps thin the light views in
// their own walk, shadow_hair.comp; the binary shadow buffer marks a whole texel for any strand, so
// it draws every strand.)
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_LOD_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_LOD_STRAND_SEGS, std430) readonly buffer StrandSegs { uvec2 strand_segments[]; };
layout(set = 0, binding = FF_B_LOD_SEGMENTS, std430) readonly buffer Segments { uvec2 segments[]; };
layout(set = 0, binding = FF_B_LOD_DRAW, std430) writeonly buffer Draw { GpuDrawSegment draw[]; };
layout(set = 0, binding = FF_B_LOD_DRAW_STRANDS, std430) writeonly buffer DrawStrands { uvec2 draw_strands[]; };
layout(set = 0, binding = FF_B_LOD_COUNTERS, std430) buffer Counters { uint counters[]; };
layout(push_constant) uniform PushBlock { GpuLodPush pc; };  // ff_shared.h

#include "thinning.glsl"

const float NEAR = 1e-4;

// (x, y) in pixels, pixels per world unit at p, and whether p is in front of the camera.
vec4 view_project(vec3 p) {
    vec3 s = camera_project(frame.camera, p);
    return vec4(s.xy, camera_pixels_per_unit(frame.camera, max(s.z, NEAR)), s.z > NEAR ? 1.0 : 0.0);
}

// Distance from p to the segment a-b (2D).
float segment_distance(vec2 p, vec2 a, vec2 b) {
    vec2 ab = b - a;
    float t = dot(ab, ab) > 0.0 ? clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0) : 0.0;
    return length(p - (a + t * ab));
}

// A strand not drawn in this view: empty slots, an empty range.
void drop(uint k, uvec2 range) {
    for (uint i = 0u; i < range.y; ++i) draw[range.x + i] = GpuDrawSegment(uvec4(0u));
    draw_strands[k] = uvec2(range.x, 0u);
}

void main() {
    for (uint k = gl_GlobalInvocationID.x; k < pc.strand_count; k += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        uvec2 range = strand_segments[k];
        uvec2 first_seg = segments[range.x];
        uint strand = first_seg.y & FF_SEG_STRAND_MASK;
        uint p0 = first_seg.x, p1 = first_seg.x + range.y;  // points p0..p1

        // Culling and the view's scale, over the strand's points.
        vec2 lo = vec2(1e30), hi = vec2(-1e30);
        bool all_front = true;
        float max_w = 0.0;
        for (uint i = p0; i <= p1; ++i) {
            vec4 q = view_project(points[i].xyz);
            all_front = all_front && q.w > 0.0;
            // Its silhouette's width across any direction is at most this (camera_strand_half_width).
            vec2 off = (q.xy - 0.5 * vec2(frame.camera.size.xy)) * (2.0 * frame.camera.eye.w / float(frame.camera.size.y));
            float w = points[i].w * q.z * sqrt(1.0 + dot(off, off));
            max_w = max(max_w, w);
            lo = min(lo, q.xy);
            hi = max(hi, q.xy);
        }
        vec2 size = vec2(frame.camera.size.xy);
        float margin = 0.5 * max_w + 2.0;
        if (all_front && (hi.x < -margin || hi.y < -margin || lo.x > size.x + margin || lo.y > size.y + margin)) {
            atomicAdd(counters[FF_LOD_CULLED], 1u);
            drop(k, range);
            continue;
        }
        float scale = 1.0;
        bool simplify = all_front && pc.lod_px > 0.0;
        if (simplify) {
            // The root's projected width: its silhouette's, across its first segment.
            vec3 r0 = camera_project(frame.camera, points[p0].xyz), r1 = camera_project(frame.camera, points[p0 + 1u].xyz);
            vec2 dir = r1.xy - r0.xy;
            vec2 across = dot(dir, dir) > 0.0 ? normalize(vec2(-dir.y, dir.x)) : vec2(0.0, 1.0);
            float width = 2.0 * camera_strand_half_width(frame.camera, points[p0].w, r0, across);
            float f = thinning_fraction(width, pc.lod_px);
            if (thinning_key(strand) >= f) {
                atomicAdd(counters[FF_LOD_THINNED], 1u);
                drop(k, range);
                continue;
            }
            scale = 1.0 / f;
        }
        // The strand keeps its slots of the full list (no allocation, no second pass): the kept
        // segments first, then empty slots (width scale 0) that the strand pass skips.
        // One streaming pass over the points, each projected once: point i is dropped when it lies
        // within lod_px / 2 of the line from the last kept point to point i + 1 (at most 8 in a row,
        // which also bounds the accumulated deviation) and that line is short. A kept point completes the segment before
        // the previous one, which is written then, now that its next point is known.
        float tol = 0.5 * pc.lod_px;
        uint n = 0u;
        uint kept = p0;                     // last kept point
        vec2 pk = view_project(points[p0].xyz).xy;
        vec2 pi = view_project(points[p0 + 1u].xyz).xy;
        bool pending = false;               // a segment (sp -> sa -> sb) waiting for its next point
        uint sp = p0, sa = p0, sb = p0;
        for (uint i = p0 + 1u; i <= p1; ++i) {
            bool keep = i == p1 || !simplify || i - kept >= 8u;
            vec2 pn = pi;
            if (!keep) {
                pn = view_project(points[i + 1u].xyz).xy;
                // Merged segments stay short (FF_LOD_MAX_SEGMENT_PX): the strand pass gives each
                // segment one thread, and a few long ones among short ones leave its lanes idle.
                keep = segment_distance(pi, pk, pn) > tol || distance(pk, pn) > FF_LOD_MAX_SEGMENT_PX;
            }
            if (keep) {
                if (pending) {
                    uint flags = (sa == p0 ? FF_SEG_ROOT : 0u);
                    draw[range.x + n] = GpuDrawSegment(uvec4(sa, strand | flags, (sb - sa) | ((sa - sp) << 8) | ((i - sb) << 16),
                                                             floatBitsToUint(scale)));
                    n++;
                    sp = sa;
                }
                sa = kept;
                sb = i;
                pending = true;
                kept = i;
                pk = pi;
            }
            if (i < p1) pi = keep ? view_project(points[i + 1u].xyz).xy : pn;
        }
        if (pending) {
            uint flags = (sa == p0 ? FF_SEG_ROOT : 0u) | FF_SEG_TIP;
            draw[range.x + n] = GpuDrawSegment(uvec4(sa, strand | flags, (sb - sa) | ((sa - sp) << 8), floatBitsToUint(scale)));
            n++;
        }
        for (uint i = n; i < range.y; ++i) draw[range.x + i] = GpuDrawSegment(uvec4(0u));
        draw_strands[k] = uvec2(range.x, n);
        atomicAdd(counters[FF_LOD_SEGMENTS], n);
        atomicAdd(counters[FF_LOD_STRANDS], 1u);
        if (range.y > n) atomicAdd(counters[FF_LOD_SIMPLIFIED], range.y - n);
    }
}
