#version 460
// Hair in the light's view, one thread per segment, the segment walked as a line in the map.
//  mode FF_HAIR_MAP_DEPTH: the hair depth map (seed Fig. 13.2b): nearest depth per texel, by
//    atomicMin on the float bits (depths are >= 0, so their bit patterns order like the floats).
//    A strand thinner than a texel marks the texels its centre line crosses; a wider one the
//    texels across its width too (across only: spreading along it would put its own nearer
//    depths onto the texels a lit strand reads).
//  mode FF_HAIR_MAP_DOM_NEAREST: the same into the deep-opacity records' first word, which keeps the
//    complemented bits (ff_shared.h): atomicMax on them finds the nearest.
//  mode FF_HAIR_MAP_OPACITY: deep opacity maps (Yuksel & Keyser 2008). Each texel the segment
//    crosses receives the optical depth -ln(1 - c) of the segment's coverage c of that texel
//    (its width times its length inside the texel, over the texel's area, times its opacity; a strand wider
//    than FF_DOM_SWEEP_WIDTH texels: its exact area in the texel, sweep_band),
//    into the layer its depth falls in, counted from the texel's nearest hair depth (shadow.glsl). Optical depth
//    adds where transmittance multiplies; it is stored in fixed point (FF_DOM_SCALE) for uint atomics.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_SHADOW_HAIR_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_SHADOW_HAIR_SEGMENTS, std430) readonly buffer Segments { GpuDrawSegment segments[]; };  // this light's draw list
layout(set = 0, binding = FF_B_SHADOW_HAIR_HAIR, std430) buffer Hair { uint hair_depth[]; };
layout(set = 0, binding = FF_B_SHADOW_HAIR_COLORS, std430) readonly buffer Colors { vec4 colors[]; };
layout(set = 0, binding = FF_B_SHADOW_HAIR_OPACITY, std430) buffer Opacity { uint dom[]; };
layout(set = 0, binding = FF_B_SHADOW_HAIR_STRAND_SEGMENTS, std430) readonly buffer StrandSegments { uvec2 strand_segments[]; };  // per strand: (first, count) in the draw list
layout(push_constant) uniform PushBlock { GpuShadowHairPush pc; };  // ff_shared.h

float shadow_texel(uint i) { return 0.0; }
#include "shadow.glsl"
#include "strand_geometry.glsl"
#include "thinning.glsl"

void deposit(GpuLight L, uint res, ivec2 t, float d, float coverage) {
    if (t.x < 0 || t.y < 0 || t.x >= int(res) || t.y >= int(res) || coverage <= 0.0) return;
    uint texel = uint(t.y) * res + uint(t.x);
    // Dense hair hits the same texels many times: a plain read skips most depth atomics.
    if (pc.mode == FF_HAIR_MAP_DEPTH) {
        uint at = pc.light * res * res + texel, bits = floatBitsToUint(d);
        if (hair_depth[at] > bits) atomicMin(hair_depth[at], bits);
        return;
    }
    uint layers = frame.shadow_mode.y;
    uint rec = (pc.light * res * res + texel) * FF_DOM_RECORD(layers);
    if (pc.mode == FF_HAIR_MAP_DOM_NEAREST) {
        uint inv = ~floatBitsToUint(d);
        if (dom[rec] < inv) atomicMax(dom[rec], inv);
        return;
    }
    // The record's nearest depth is set: the depth walk visited this texel with this same strand.
    float d0 = uintBitsToFloat(~dom[rec]);
    float start, thick;
    uint k = min(dom_layer(max(d - d0, 0.0) / dom_spacing(L), dom_growth(L), layers, start, thick), layers - 1u);
    float sigma = fast_neg_log(1.0 - min(coverage, 0.999));
    atomicAdd(dom[rec + 1u + k], uint(sigma * FF_DOM_SCALE + 0.5));
}

// The walk's current texel: its line length so far is deposited when the walk leaves it, so the
// pieces of consecutive segments of one strand inside one texel add up to one coverage (their
// coverages add; only different strands combine as independent occluders).
struct Run {
    ivec2 cell;
    float len;    // line length inside the cell, texels
    float depth;  // normalized depth where the walk entered the cell
    vec2 across;  // unit vector across the line
    int m;        // texels across the strand's width
    float w_edge; // width covered in each of the outer two (the inner ones are covered fully), texels
    float opacity;
};

void flush(GpuLight L, uint res, Run r) {
    if (r.m == 0) return;
    if (r.m == 1) {
        // A strand thinner than a texel (most hair): its one texel, without the loop across the width (the loop
        // below, at m = 1, deposits the same into the same texel; this cost 20-25% of the depth walk).
        deposit(L, res, r.cell, r.depth, pc.mode == FF_HAIR_MAP_DEPTH ? 1.0 : min(r.w_edge * r.len, 1.0) * r.opacity);
        return;
    }
    for (int k = 0; k < r.m; ++k) {
        vec2 off = (float(k) - 0.5 * float(r.m - 1)) * r.across;
        float w = k == 0 || k == r.m - 1 ? r.w_edge : 1.0;
        float cov = pc.mode == FF_HAIR_MAP_DEPTH ? 1.0 : min(w * r.len, 1.0) * r.opacity;
        deposit(L, res, ivec2(floor(vec2(r.cell) + 0.5 + off)), r.depth, cov);
    }
}


// Wide strands in the deep-opacity walks: the segment's band, w texels wide across its centre line ta -> tb,
// swept column by column along its major axis, each texel receiving its exact share of the band's area in one
// deposit. Spreading m texels across a walked centre line instead let two of them round to one texel on an
// oblique line (a 1.5-texel strand at 45 degrees cast half its shadow) and split one texel's coverage between
// neighbouring steps, combined as independent occluders. The band's cross-section in a column is
// [lo(u), lo(u) + hv], lo linear in u.
// g(z) = integral of clamp(t, 0, hv) dt from 0 to z.
float band_g(float z, float hv) { return z <= 0.0 ? 0.0 : z <= hv ? 0.5 * z * z : hv * (z - 0.5 * hv); }
// Integral over u in [0, du] of clamp(y - lo(u), 0, hv), with z0 = y - lo(0), z1 = y - lo(du).
float band_below(float z0, float z1, float du, float hv) {
    return abs(z0 - z1) > 1e-6 ? du * (band_g(z0, hv) - band_g(z1, hv)) / (z0 - z1) : du * clamp(z0, 0.0, hv);
}

void sweep_band(GpuLight L, uint res, vec2 ta, vec2 tb, vec4 qa, vec4 qb, float w, float opacity, bool spot) {
    vec2 d = tb - ta;
    bool xmajor = abs(d.x) >= abs(d.y);
    // (u, v): u along the major axis, v along the minor one.
    vec2 a = xmajor ? ta : ta.yx, b = xmajor ? tb : tb.yx;
    if (a.x > b.x) {
        vec2 t = a;
        a = b;
        b = t;
        vec4 q = qa;
        qa = qb;
        qb = q;
    }
    float du_total = b.x - a.x;
    float slope = du_total > 1e-6 ? (b.y - a.y) / du_total : 0.0;
    float hv = w * sqrt(1.0 + slope * slope);  // the band's extent along v
    // The segment owns the columns whose centres lie in [a.x, b.x), and covers each whole with its line
    // extended: consecutive segments of a strand own disjoint columns that tile its length, so no column of a
    // joint gets two partial deposits (which would combine as independent occluders and lose area).
    // A segment too short to own a column (a whole short strand, or one seen almost end-on) deposits its own
    // extent in the column of its midpoint instead, so that it still casts its area.
    int c0 = int(ceil(a.x - 0.5)), c1 = int(ceil(b.x - 0.5)) - 1;
    const bool own = c0 <= c1;
    if (!own) c0 = c1 = int(floor(0.5 * (a.x + b.x)));
    for (int c = c0; c <= c1 && c - c0 < 16384; ++c) {
        float u0 = own ? float(c) : a.x, u1 = own ? float(c + 1) : b.x, du = u1 - u0;
        float lo0 = a.y + slope * (u0 - a.x) - 0.5 * hv, lo1 = lo0 + slope * du;
        float t = du_total > 1e-6 ? clamp((0.5 * (u0 + u1) - a.x) / du_total, 0.0, 1.0) : 0.5;
        float z = spot ? 1.0 / mix(1.0 / qa.w, 1.0 / qb.w, t) : mix(qa.w, qb.w, t);
        float depth = max((z - L.depth.x) / (L.depth.y - L.depth.x), 0.0);
        int r0 = int(floor(min(lo0, lo1))), r1 = int(floor(max(lo0, lo1) + hv));
        float below = band_below(float(r0) - lo0, float(r0) - lo1, du, hv);  // 0: nothing lies below row r0
        for (int r = r0; r <= r1 && r - r0 < 128; ++r) {
            float above = band_below(float(r + 1) - lo0, float(r + 1) - lo1, du, hv);
            float area = above - below;
            below = above;
            ivec2 texel = xmajor ? ivec2(c, r) : ivec2(r, c);
            deposit(L, res, texel, depth, pc.mode == FF_HAIR_MAP_DEPTH ? 1.0 : min(area, 1.0) * opacity);
        }
    }
}

// The end b of the segment walked last, as loaded and projected: the next segment of the strand starts there.
struct EndCache {
    uint index;
    vec4 point, q;
    float alpha;
};

void draw_segment(uint s, float thin_widen, inout Run run, inout EndCache end) {
    GpuLight L = frame.lights[pc.light];
    uint res = pc.res;
    GpuDrawSegment seg = segments[s];
    uint ip, ia, ib, in_;
    draw_points(seg, ip, ia, ib, in_);
    vec4 a, qa;
    float alpha_a;
    if (ia == end.index) {
        a = end.point;
        qa = end.q;
        alpha_a = end.alpha;
    } else {
        a = points[ia];
        qa = hair_project(L, a.xyz);
        alpha_a = colors[ia].a;
    }
    vec4 b = points[ib], qb = hair_project(L, b.xyz);
    float alpha_b = colors[ib].a;
    end = EndCache(ib, b, qb, alpha_b);
    float widen = uintBitsToFloat(seg.v.w) * thin_widen;
    a.w *= widen;
    b.w *= widen;
    float opacity = 0.5 * (alpha_a + alpha_b);
    if (qa.w <= L.depth.x && qb.w <= L.depth.x) return;  // behind a spot light
    // Clip to the near plane so the perspective divide stays finite.
    if (qa.w <= L.depth.x || qb.w <= L.depth.x) {
        float t = (L.depth.x * 1.0001 - qa.w) / (qb.w - qa.w);
        vec3 c = mix(a.xyz, b.xyz, t);
        if (qa.w <= L.depth.x) { qa = hair_project(L, c); a.xyz = c; }
        else { qb = hair_project(L, c); b.xyz = c; }
    }
    vec2 ta = (qa.xy * 0.5 + 0.5) * float(res);
    vec2 tb = (qb.xy * 0.5 + 0.5) * float(res);
    // Width w in texels (at the nearer end). It spans m = ceil(w) texels across the line, centred on
    // it: the inner m - 2 covered fully, the outer two (w - m + 2) / 2 each (w itself when m = 1),
    // so the deposited area is exactly w x length (up to 32 texels across; a wider strand is drawn
    // 32 texels wide).
    float w = 0.5 * (a.w + b.w) / hair_texel_size(L, max(min(qa.w, qb.w), 1e-6));
    int m = int(clamp(ceil(w), 1.0, 32.0));
    float w_edge = m == 1 ? w : min(0.5 * (w - float(m) + 2.0), 1.0);
    vec2 dir2 = tb - ta;
    float line_len = length(dir2);
    vec2 across = line_len > 0.0 ? vec2(-dir2.y, dir2.x) / line_len : vec2(1.0, 0.0);
    bool spot = uint(L.origin.w) == FF_LIGHT_SPOT;
    // A spot light's view is a perspective one: a round strand's silhouette off its axis is wider than
    // its diameter (spot_silhouette_factor).
    if (spot && line_len > 0.0) {
        w *= spot_silhouette_factor(L, across, 0.5 * (a.xyz + b.xyz));
        m = int(clamp(ceil(w), 1.0, 32.0));
        w_edge = m == 1 ? w : min(0.5 * (w - float(m) + 2.0), 1.0);
    }
    if (pc.mode != FF_HAIR_MAP_DEPTH && w > FF_DOM_SWEEP_WIDTH && line_len >= 1e-6) {
        // Wider than FF_DOM_SWEEP_WIDTH: each texel's exact share, in one deposit per segment (sweep_band). Both
        // deep-opacity walks take this path alike, so the nearest depths cover every texel deposited into.
        flush(L, res, run);
        run.m = 0;
        sweep_band(L, res, ta, tb, qa, qb, min(w, 32.0), opacity, spot);
        return;
    }
    if (line_len < 1e-6) {
        // Seen end-on from the light: a disc of diameter w.
        float d = max((0.5 * (qa.w + qb.w) - L.depth.x) / (L.depth.y - L.depth.x), 0.0);
        deposit(L, res, ivec2(floor(ta)), d, pc.mode == FF_HAIR_MAP_DEPTH ? 1.0 : min(0.785398 * w * w, 1.0) * opacity);
        return;
    }
    // Exact grid traversal (Amanatides & Woo 1987): every texel the centre line crosses, with the
    // length of line inside it, so that the deposited area is exactly w x length.
    ivec2 cell = ivec2(floor(ta));
    ivec2 stepv = ivec2(dir2.x > 0.0 ? 1 : -1, dir2.y > 0.0 ? 1 : -1);
    vec2 inv = vec2(dir2.x != 0.0 ? 1.0 / abs(dir2.x) : 1e30, dir2.y != 0.0 ? 1.0 / abs(dir2.y) : 1e30);
    vec2 frac_ = ta - vec2(cell);
    vec2 tmax = vec2(dir2.x > 0.0 ? (1.0 - frac_.x) : frac_.x, dir2.y > 0.0 ? (1.0 - frac_.y) : frac_.y) * inv;
    vec2 tdelta = inv;
    float t = 0.0;
    for (uint it = 0u; it < 16384u; ++it) {
        float t_next = min(min(tmax.x, tmax.y), 1.0);
        float run_len = (t_next - t) * line_len;
        if (cell == run.cell && run.m > 0) {
            run.len += run_len;
        } else {
            flush(L, res, run);
            // Light-space depth where the walk enters the texel: linear in an orthographic map,
            // 1/z linear in a perspective one.
            float z = spot ? 1.0 / mix(1.0 / qa.w, 1.0 / qb.w, t) : mix(qa.w, qb.w, t);
            run = Run(cell, run_len, max((z - L.depth.x) / (L.depth.y - L.depth.x), 0.0), across, m, w_edge, opacity);
        }
        if (t_next >= 1.0) break;
        t = t_next;
        if (tmax.x < tmax.y) {
            cell.x += stepv.x;
            tmax.x += tdelta.x;
        } else {
            cell.y += stepv.y;
            tmax.y += tdelta.y;
        }
    }
}

void main() {
    // One thread per strand, its segments in order (grid-stride: dispatches are capped at 65535 groups).
    for (uint k = gl_GlobalInvocationID.x; k < pc.strand_count; k += gl_NumWorkGroups.x * FF_LINEAR_GROUP) {
        uvec2 range = strand_segments[k];
        if (range.y == 0u) continue;
        GpuLight L = frame.lights[pc.light];
        // Thinning by the root's width in this light's hair map; both deep-opacity walks decide alike.
        float widen = 1.0;
        if (pc.thin_px > 0.0) {
            GpuDrawSegment first = segments[range.x];
            uint ip, ia, ib, in_;
            draw_points(first, ip, ia, ib, in_);
            vec4 root = points[ia];
            vec4 q = hair_project(L, root.xyz);
            if (uint(L.origin.w) != FF_LIGHT_SPOT || q.w > L.depth.x) {  // a root behind a spot light: kept whole
                float f = thinning_fraction(root.w / hair_texel_size(L, q.w), pc.thin_px);
                if (thinning_key(first.v.y & FF_SEG_STRAND_MASK) >= f) continue;
                widen = 1.0 / f;
            }
        }
        Run run;
        run.m = 0;
        run.cell = ivec2(-1000000);
        EndCache end;
        end.index = ~0u;
        for (uint s = range.x; s < range.x + range.y; ++s) draw_segment(s, widen, run, end);
        flush(L, pc.res, run);
    }
}
