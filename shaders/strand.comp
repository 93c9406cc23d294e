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
layout(set = 0, binding = 1, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = 2, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = 3, std430) readonly buffer Segments { GpuDrawSegment segments[]; };  // this view's draw list
layout(set = 0, binding = 4, std430) readonly buffer Intensity { vec4 intensity[]; };  // hair_shade.comp
layout(set = 0, binding = 5, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = 6, std430) buffer Heads { uint heads[]; };
layout(set = 0, binding = 7, std430) writeonly buffer Nodes { GpuFragment nodes[]; };
layout(set = 0, binding = 8, std430) buffer Stats { uint stats[]; };
layout(push_constant) uniform Push {
    uint segment_count;
    uint band_y0;
    uint band_y1;
    uint capacity;
    uint stats_offset;  // this band's FF_STAT_COUNT counters
    uint method;        // FF_HAIR_*
} pc;

#include "strand_geometry.glsl"

const float NEAR = 1e-4;

vec2 screen_dir(vec2 a, vec2 b, vec2 fallback) {
    vec2 d = b - a;
    float l = length(d);
    return l > 1e-7 ? d / l : fallback;
}

// Joint edge at screen point s between screen directions din and dout: unit normal (on dout's left) and
// half length, for a strand of the given diameter there (its exact silhouette half width across the
// edge's normal, camera.glsl). Both segments meeting at a joint compute it from the same inputs, so they
// build a bit-identical shared edge.
void joint(vec2 din, vec2 dout, float diameter, vec3 s, out vec2 n, out float m) {
    vec2 bis = din + dout;
    float bl = length(bis);
    if (bl < 1e-4) {  // folds back on itself: a plain butt edge
        n = vec2(-dout.y, dout.x);
        m = camera_strand_half_width(frame.camera, diameter, s, n);
        return;
    }
    bis /= bl;
    n = vec2(-bis.y, bis.x);
    // cos of half the turn angle. Mitres are limited to 4 half widths.
    float c = sqrt(max(0.5 * (1.0 + dot(din, dout)), 0.0));
    m = camera_strand_half_width(frame.camera, diameter, s, n) / max(c, 0.25);
}

void draw_segment(uint s) {
    GpuCamera cam = frame.camera;
    GpuDrawSegment seg = segments[s];
    uint ip, i0, i1, in_;
    draw_points(seg, ip, i0, i1, in_);
    bool root = (seg.v.y & FF_SEG_ROOT) != 0u;
    bool tip = (seg.v.y & FF_SEG_TIP) != 0u;
    vec4 P0 = points[i0], P1 = points[i1];
    float widen = uintBitsToFloat(seg.v.w);  // level of detail: kept strands are widened
    if (!(widen > 0.0)) return;               // an empty slot of the draw list
    P0.w *= widen;
    P1.w *= widen;
    if (!(length(P1.xyz - P0.xyz) > 0.0)) return;  // a degenerate segment covers nothing

    vec3 s0 = camera_project(cam, P0.xyz), s1 = camera_project(cam, P1.xyz);
    if (s0.z <= NEAR || s1.z <= NEAR) return;  // segments crossing the camera plane are not drawn

    // Neighbours (for mitred joints), and smooth tangents.
    vec3 sp = s0, sn = s1;
    if (!root) sp = camera_project(cam, points[ip].xyz);
    if (!tip) sn = camera_project(cam, points[in_].xyz);

    vec2 a = screen_dir(s0.xy, s1.xy, vec2(1.0, 0.0));
    vec2 perp = vec2(-a.y, a.x);
    // The silhouette's exact half widths across the segment (camera.glsl); interior joints take theirs
    // across the mitre.
    float h0 = camera_strand_half_width(cam, P0.w, s0, perp);
    float h1 = camera_strand_half_width(cam, P1.w, s1, perp);
    vec2 n0 = perp, n1 = perp;
    float m0 = h0, m1 = h1;
    if (!root && sp.z > NEAR) joint(screen_dir(sp.xy, s0.xy, a), a, P0.w, s0, n0, m0);
    if (!tip && sn.z > NEAR) joint(a, screen_dir(s1.xy, sn.xy, a), P1.w, s1, n1, m1);
    // Round ends (README "Conventions"): the root and tip are balls of the strand's diameter, whose image
    // is (to first order) the ellipse with support r |J^T n| in every screen direction n; the cap is its
    // half beyond the end edge: half width across, and along the segment its extent in that direction.
    float cap0 = root ? camera_strand_half_width(cam, P0.w, s0, -a) : 0.0;
    float cap1 = tip ? camera_strand_half_width(cam, P1.w, s1, a) : 0.0;
    Footprint f = segment_footprint(s0.xy, s1.xy, n0, m0, n1, m1, h0, h1, cap0, cap1);

    vec2 lo, hi;
    footprint_bounds(f, lo, hi);
    int x0 = max(int(floor(lo.x)), 0), x1 = min(int(floor(hi.x)), int(cam.size.x) - 1);
    int y0 = max(int(floor(lo.y)), int(pc.band_y0)), y1 = min(int(floor(hi.y)), int(pc.band_y1) - 1);
    if (x0 > x1 || y0 > y1) return;

    vec4 c0 = colors[i0], c1 = colors[i1];
    vec3 I0 = intensity[i0].rgb, I1 = intensity[i1].rgb;

    float slen = length(s1.xy - s0.xy);
    float reach = max(max(m0, m1), max(cap0, cap1)) + 0.75;  // > half the pixel diagonal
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
                    float sc = slen > 1e-6 ? clamp(along / slen, 0.0, 1.0) : 0.5;
                    tt = sc * s0.z / ((1.0 - sc) * s1.z + sc * s0.z);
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
