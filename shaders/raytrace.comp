#version 460
// Reference renderer (seed 13.2, brute force): meshes as triangles and every strand segment as an
// explicit cone frustum (its two end radii) and every strand point as a ball (round joints and
// ends), in one BVH. Each pixel's square is supersampled on a jittered n x n grid; every hit is
// shaded with exact ray-traced shadows (meshes and hair are opaque occluders; a strand's own segment
// and its neighbours do not shadow it, as in the blending method) and the same shading functions. A strand with opacity < 1 is hit
// stochastically with probability = opacity. One dispatch adds `rows` sample rows to an
// accumulation buffer (sum of premultiplied colour, hit count), so long renders report progress.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"

layout(local_size_x = FF_TILE_X, local_size_y = FF_TILE_Y) in;
layout(set = 0, binding = FF_B_RT_TRI_POS, std430) readonly buffer TriPos { vec4 tri_pos[]; };
layout(set = 0, binding = FF_B_RT_TRI_NRM, std430) readonly buffer TriNrm { vec4 tri_nrm[]; };
layout(set = 0, binding = FF_B_RT_MATERIALS, std430) readonly buffer Materials { GpuMeshMaterial materials[]; };
layout(set = 0, binding = FF_B_RT_NODES, std430) readonly buffer Nodes { GpuBvhNode bvh_nodes[]; };
layout(set = 0, binding = FF_B_RT_PRIMS, std430) readonly buffer Prims { uint bvh_prims[]; };
layout(set = 0, binding = FF_B_RT_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_RT_COLORS, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = FF_B_RT_SEGMENTS, std430) readonly buffer Segments { uvec2 segments[]; };
layout(set = 0, binding = FF_B_RT_STRAND_MAT, std430) readonly buffer StrandMat { uint strand_material[]; };
layout(set = 0, binding = FF_B_RT_HAIR_MATERIALS, std430) readonly buffer HairMaterials { GpuHairMaterial hair_materials[]; };
layout(set = 0, binding = FF_B_RT_ACCUM, std430) buffer Accum { vec4 accum[]; };
layout(set = 0, binding = FF_B_RT_DEPTH, std430) buffer Depth { float accum_depth[]; };
layout(push_constant) uniform PushBlock { GpuRaytracePush pc; };  // ff_shared.h

#include "intersect.glsl"
#include "kajiya_kay.glsl"
#include "strand_geometry.glsl"

// Segments a shadow ray ignores: the shading point's own segment and its neighbours.
uint g_skip_strand = 0xffffffffu;
uint g_skip_segment = 0u;

// Whether p lies inside the frustum from point i to point i + 1 (radii from their diameters), or inside
// the ball of point q (xyz + diameter). Only asked of points near the strand (ray origins on other
// strands), where the squares do not cancel.
bool inside_frustum(uint i, vec3 p) {
    vec4 a = points[i], b = points[i + 1u];
    vec3 ax = b.xyz - a.xyz;
    float len = length(ax);
    if (!(len > 0.0)) return false;
    ax /= len;
    vec3 ap = p - a.xyz;
    float s = dot(ap, ax);
    if (s < 0.0 || s > len) return false;
    float r = 0.5 * mix(a.w, b.w, s / len);
    vec3 perp = ap - s * ax;
    return dot(perp, perp) < r * r;
}
bool inside_ball(vec4 q, vec3 p) { return dot(p - q.xyz, p - q.xyz) < 0.25 * q.w * q.w; }

// Entry distance of the ray o + t d (d unit) into the ball of radius r around the origin, with oc = o - centre;
// -1 when it misses or starts inside. From the closest approach, so nothing cancels.
float ball_hit(vec3 oc, vec3 d, float r) {
    float tb = -dot(oc, d);
    vec3 q = oc + tb * d;
    float h2 = r * r - dot(q, q);
    return h2 >= 0.0 && tb - sqrt(h2) > 0.0 ? tb - sqrt(h2) : -1.0;
}

// Ray against segment s: a cone frustum from radius r0 at point a to r1 at point b (half the
// diameters; a cylinder when they are equal), with the balls at its points (see below): the strand is
// the union of its frusta and point balls, a round tube bent at its points with round ends (as
// Mitsuba's and Embree's round linear curves are). Returns (t, u, 0): u in [0, 1] along the axis.
//
// Precision: a strand is ~1e-4 of its distance wide. Solving the quadric with the origin at the eye
// subtracts r^2 (~1e-6 at 10 units for a quarter pixel) from |o - axis|^2 (~100), below the float
// spacing there: the hit/miss decision becomes rounding noise that widens thin strands (it made 0.25 px
// strands 1.4x too wide). So the origin is first moved along the ray to its closest approach to the
// axis line; every term of the quadratic is then of the size of the strand itself, and the only
// rounding left is that of the moved origin, a positional jitter of a few float spacings of the
// distance (unbiased, ~1% of a 0.02 px strand's width at most).
vec3 segment_hit(uint s, vec3 o, vec3 d) {
    uvec2 seg = segments[s];
    if ((seg.y & FF_SEG_STRAND_MASK) == g_skip_strand && s + 1u >= g_skip_segment && s <= g_skip_segment + 1u)
        return vec3(-1.0);
    vec4 a = points[seg.x], b = points[seg.x + 1u];
    vec3 ax = b.xyz - a.xyz;
    float len = length(ax);
    if (!(len > 0.0)) return vec3(-1.0);
    ax /= len;
    float r0 = 0.5 * a.w, r1 = 0.5 * b.w;
    float k = (r1 - r0) / len;  // radius slope along the axis
    vec3 oc = o - a.xyz;
    float dd = dot(d, ax);
    vec3 dp = d - dd * ax;
    float dp2 = dot(dp, dp);  // sin^2 of the angle between ray and axis (d is unit)
    // Shift: the closest approach of the two lines, or for a ray along the axis the point nearest
    // the segment's middle.
    float tc = dp2 > 1e-12 ? -dot(oc - dot(oc, ax) * ax, dp) / dp2 : dot(0.5 * len * ax - oc, d);
    vec3 q = oc + tc * d;
    float qd = dot(q, ax);
    vec3 qp = q - qd * ax;
    float best = -1.0, bu = 0.0;
    // Side: |qp + t dp| = r0 + k (qd + t dd), t measured from the shifted origin. A <= 0 only for a
    // ray within atan(k) of the axis: then the balls (or the neighbouring segments) are what it hits.
    float R = r0 + k * qd;
    float A = dp2 - k * k * dd * dd;
    float B = dot(qp, dp) - k * dd * R;
    float C = dot(qp, qp) - R * R;
    float disc = B * B - A * C;
    if (A > 0.0 && disc >= 0.0) {
        float t = (-B - sqrt(disc)) / A;
        float ax_t = qd + t * dd;
        if (tc + t > 0.0 && ax_t >= 0.0 && ax_t <= len) {
            best = tc + t;
            bu = ax_t / len;
        }
    }
    // The strand's points are balls of their diameter: round joints (a bend has neither a gap on its
    // outside nor a notch) and round ends. Each segment owns the ball at its first point (every point
    // but the tip is the first point of exactly one segment) and the tip segment the tip's. Solved
    // from the ray's closest approach to the centre, like the side.
    bool root = (seg.y & FF_SEG_ROOT) != 0u, tip = (seg.y & FF_SEG_TIP) != 0u;
    float ball0 = ball_hit(oc, d, r0);
    float ball1 = tip ? ball_hit(o - b.xyz, d, r1) : -1.0;
    if (best < 0.0 && ball0 < 0.0 && ball1 < 0.0) return vec3(-1.0);
    // A ray that starts inside the strand's tube leaves it without hitting it (the tube is one solid:
    // its parts overlap at joints, and a shadow ray from a strand lodged in a thick neighbour must not
    // be shadowed by the neighbour's inner surfaces). Entering roots behind the origin already miss;
    // this is the origin inside the neighbouring parts, tested only for a ray that hit something.
    bool inside = inside_ball(a, o) || inside_ball(b, o) || (!root && inside_frustum(seg.x - 1u, o)) ||
                  (!tip && inside_frustum(seg.x + 1u, o));
    if (inside) return vec3(-1.0);
    bool in_own = (ball0 > 0.0 || ball1 > 0.0) && inside_frustum(seg.x, o);
    if (ball0 > 0.0 && !in_own && (best < 0.0 || ball0 < best)) {
        best = ball0;
        bu = 0.0;
    }
    if (ball1 > 0.0 && !in_own && (best < 0.0 || ball1 < best)) {
        best = ball1;
        bu = 1.0;
    }
    return vec3(best, bu, 0.0);
}

#define FF_BVH_CUSTOM_LEAF
vec3 bvh_leaf_hit(uint prim, vec3 o, vec3 d) {
    if (prim < pc.triangle_count)
        return intersect_triangle(o, d, tri_pos[3u * prim].xyz, tri_pos[3u * prim + 1u].xyz, tri_pos[3u * prim + 2u].xyz);
    return segment_hit(prim - pc.triangle_count, o, d);
}
#include "bvh.glsl"

uint hash(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}
float rand01(inout uint state) {
    state = hash(state + 0x9e3779b9u);
    return float(state >> 8) * (1.0 / 16777216.0);
}

// Exact visibility of light L from p (0 or 1); spot lights also need p inside the cone.
float visibility(GpuLight L, vec3 p, out vec3 l) {
    bool spot = uint(L.origin.w) == FF_LIGHT_SPOT;
    float tmax = 1e30;
    if (spot) {
        vec3 v = L.origin.xyz - p;
        tmax = length(v);
        l = v / tmax;
        if (dot(-l, L.direction.xyz) < L.direction.w) return 0.0;
    } else {
        l = -L.direction.xyz;
    }
    Hit h = bvh_trace(p, l, 0.0, tmax, true);
    return h.t < 0.0 ? 1.0 : 0.0;
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    GpuCamera cam = frame.camera;
    if (px.x >= cam.size.x || px.y >= cam.size.y) return;
    uint pix = px.y * cam.size.x + px.x;
    vec4 sum = vec4(0.0);
    float nearest = accum_depth[pix];
    for (uint j = pc.row0; j < pc.row0 + pc.rows && j < pc.n; ++j) {
        for (uint i = 0u; i < pc.n; ++i) {
            uint rng = hash(pix * 0x632be5abu + hash(j * pc.n + i));
            vec2 sub = (vec2(i, j) + vec2(rand01(rng), rand01(rng))) / float(pc.n);
            vec3 d = camera_ray(cam, vec2(px) + sub);
            vec3 o = cam.eye.xyz;
            float travelled = 0.0;
            // Up to 16 transparent strand crossings per sample.
            for (int pass = 0; pass < 16; ++pass) {
                g_skip_strand = 0xffffffffu;
                Hit h = bvh_trace(o, d, 0.0, 1e30, false);
                if (h.t < 0.0) break;
                float t_total = travelled + h.t;
                vec3 p = o + h.t * d;
                if (h.prim < pc.triangle_count) {
                    uint b = 3u * h.prim;
                    vec3 nrm = normalize((1.0 - h.uv.x - h.uv.y) * tri_nrm[b].xyz + h.uv.x * tri_nrm[b + 1u].xyz +
                                         h.uv.y * tri_nrm[b + 2u].xyz);
                    if (dot(nrm, d) > 0.0) nrm = -nrm;
                    vec3 albedo = materials[uint(tri_pos[b].w)].albedo.rgb;
                    vec3 c = frame.ambient.rgb * albedo;
                    vec3 q = p + nrm * (1e-4 * (1.0 + length(p)));
                    for (uint li = 0u; li < frame.counts.x; ++li) {
                        vec3 l;
                        float v = visibility(frame.lights[li], q, l);
                        float ndl = dot(nrm, l);
                        if (v > 0.0 && ndl > 0.0) c += frame.lights[li].radiance.rgb * albedo * ndl;
                    }
                    sum += vec4(c, 1.0);
                    nearest = min(nearest, t_total);
                    break;
                }
                uint s = h.prim - pc.triangle_count;
                uvec2 seg = segments[s];
                float u = h.uv.x;
                vec4 c0 = colors[seg.x], c1 = colors[seg.x + 1u];
                if (rand01(rng) >= mix(c0.a, c1.a, u)) {  // passes through a transparent strand
                    o = p + d * 1e-5 * (1.0 + t_total);
                    travelled = t_total;
                    continue;
                }
                vec3 a = points[seg.x].xyz, bpt = points[seg.x + 1u].xyz;
                vec3 tan0, tan1;
                segment_tangents(seg, tan0, tan1);
                vec3 tt = normalize(mix(tan0, tan1, u));
                vec3 axis_p = mix(a, bpt, u);
                GpuHairMaterial m = hair_materials[strand_material[seg.y & FF_SEG_STRAND_MASK]];
                vec3 kd = mix(c0.rgb, c1.rgb, u);
                vec3 e = normalize(cam.eye.xyz - axis_p);
                vec3 c = m.ambient.rgb;
                g_skip_strand = seg.y & FF_SEG_STRAND_MASK;
                g_skip_segment = s;
                for (uint li = 0u; li < frame.counts.x; ++li) {
                    vec3 l;
                    float v = visibility(frame.lights[li], axis_p, l);
                    if (v > 0.0)
                        c += frame.lights[li].radiance.rgb * kajiya_kay(tt, l, e, kd, m.specular.rgb, m.specular.w, m.params.x);
                }
                sum += vec4(c, 1.0);
                nearest = min(nearest, t_total);
                break;
            }
        }
    }
    accum[pix] += sum;
    accum_depth[pix] = nearest;
}
