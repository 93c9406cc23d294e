#version 460
// Strand pass (seed 13.3.3.2): one thread per segment. The segment's screen footprint (coverage.glsl)
// is intersected with every pixel square it touches; each touched pixel whose hairless depth is
// farther than the strand gets a fragment (depth, intensity I of Eq. 13.3, coverage A) appended to
// its linked list. Intensity is shaded at the two ends (hair_shade.comp, once per point) and
// interpolated; A is the exact covered fraction times the strand's opacity.
// Only rows in [band_y0, band_y1) are stored: a frame whose fragments exceed the node pool is
// rendered in bands (engine/render/strand_pass.cpp).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"
#include "coverage.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_STRAND_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_STRAND_COLORS, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = FF_B_STRAND_SEGMENTS, std430) readonly buffer Segments { GpuDrawSegment segments[]; };  // this view's draw list
layout(set = 0, binding = FF_B_STRAND_INTENSITY, std430) readonly buffer Intensity { vec4 intensity[]; };  // hair_shade.comp
layout(set = 0, binding = FF_B_STRAND_SURF_DEPTH, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = FF_B_STRAND_HEADS, std430) buffer Heads { uint heads[]; };
layout(set = 0, binding = FF_B_STRAND_NODES, std430) writeonly buffer Nodes { GpuFragment nodes[]; };
layout(set = 0, binding = FF_B_STRAND_STATS, std430) buffer Stats { uint stats[]; };
layout(push_constant) uniform PushBlock { GpuStrandPush pc; };  // ff_shared.h

#include "strand_geometry.glsl"

#include "strand_raster.glsl"

void draw_segment(uint s) {
    GpuCamera cam = frame.camera;
    SegmentRaster r;
    if (!segment_raster(s, r)) return;
    Footprint f = r.f;
    vec2 lo, hi;
    footprint_bounds(f, lo, hi);
    ivec2 plo = floor_int(lo), phi = floor_int(hi);
    int x0 = max(plo.x, 0), x1 = min(phi.x, int(cam.size.x) - 1);
    int y0 = max(plo.y, int(pc.band_y0)), y1 = min(phi.y, int(pc.band_y1) - 1);
    if (x0 > x1 || y0 > y1) return;
    uint i0 = r.i0, i1 = r.i1;
    vec4 P0 = r.P0, P1 = r.P1;
    vec3 s0 = r.s0, s1 = r.s1;
    vec2 a = r.a, perp = vec2(-a.y, a.x);

    vec4 c0 = colors[i0], c1 = colors[i1];
    vec3 I0 = intensity[i0].rgb, I1 = intensity[i1].rgb;

    float slen = r.slen;
    float reach = r.reach + 0.75;  // > half the pixel diagonal
    uint culled = 0u;
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            vec2 c = vec2(x, y) + 0.5;
            vec2 rel = c - s0.xy;
            float across = dot(rel, perp);
            float along = dot(rel, a);
            bool emit = false;
            float depth = 0.0, cov = 0.0, tt = 0.0;
            uint pix = uint(y) * cam.size.x + uint(x);
            if (abs(across) <= reach && along >= -reach && along <= slen + reach) {
                // Aliased z-buffer hair: a pixel is covered, fully and opaquely, when its centre is
                // within half a pixel of the centre line.
                float A = pc.method == FF_HAIR_ZBUFFER
                              ? ((abs(across) <= 0.5 && along >= 0.0 && along < slen) ? 1.0 : 0.0)
                              : footprint_coverage(f, vec2(x, y));
                if (A > 0.0) {
                    // Screen parameter -> segment parameter (perspective-correct), then the
                    // distance along this pixel's primary ray.
                    tt = segment_param(r, c);
                    depth = length(mix(P0.xyz, P1.xyz, tt) - cam.eye.xyz);
                    if (depth >= surface_depth[pix]) {
                        culled++;
                    } else {
                        cov = pc.method == FF_HAIR_ZBUFFER ? 1.0 : A * mix(c0.a, c1.a, tt);
                        emit = cov > 0.0;
                    }
                }
            }
            // Nodes are allocated for the whole subgroup at once: one atomic per subgroup and
            // iteration instead of one per fragment (a single shared counter does not scale).
            uvec4 ballot = subgroupBallot(emit);
            uint n = subgroupBallotBitCount(ballot);
            if (n == 0u) continue;
            uint base = 0u;
            if (subgroupElect()) base = atomicAdd(stats[pc.stats_offset + FF_STAT_FRAGMENTS], n);
            base = subgroupBroadcastFirst(base);
            if (!emit) continue;
            uint node = base + subgroupBallotExclusiveBitCount(ballot);
            if (node >= pc.capacity) {
                atomicAdd(stats[pc.stats_offset + FF_STAT_POOL_OVERFLOW], 1u);
                continue;
            }
            vec3 I = mix(I0, I1, tt);
            uint prev = atomicExchange(heads[pix], node);
            // Unsorted blending sorts by submission instead of depth: later segments have smaller keys
            // and so are blended later, on top.
            float key = pc.method == FF_HAIR_UNSORTED ? float(pc.segment_count - s) : depth;
            nodes[node] = GpuFragment(key, packHalf2x16(I.rg), packHalf2x16(vec2(I.b, cov)), prev);
        }
    }
    if (culled > 0u) atomicAdd(stats[pc.stats_offset + FF_STAT_DEPTH_CULLED], culled);
}

void main() {
    // Grid-stride loop: dispatches are capped at 65535 groups.
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP)
        draw_segment(s);
}
