#version 460
// Tile resolve (tiled visibility, README "Strand visibility"): one workgroup of FF_STRAND_TILE^2
// invocations per tile. The tile's entries (strand_bin.comp), sorted front to back by their key
// (strand_sort.comp), are taken in that order in batches of up to FF_TILE_BATCH, each in two steps:
//  1. fragments (one invocation per entry, as SIMD lanes like a CPU's: each visits its own footprint's
//     candidate pixels of the tile, a mask built first): exact coverage A (coverage.glsl), the depth test against the hairless
//     surface, the 8 x 8 sample mask (coverage_mask.glsl), the interpolated intensity; stored in
//     workgroup memory. Each entry reserves its candidate pixels in the tile (a batch ends
//     early where FF_TILE_FRAGMENTS would overflow: the rest is the next batch's), stores its fragments
//     in pixel order and marks, per pixel, that it left one there;
//  2. visibility (one invocation per pixel): the pixel's own fragments in entry order,
//     - mask (the A-buffer): a fragment adds its intensity with weight A x (its samples not covered
//       yet / its samples) and covers them: exact areas stay the weights, masks only decide what
//       hides what. A pixel whose mask is full is done. Translucent fragments (opacity < 1), and
//       fragments whose footprint holds no sample (thinner than 1/8 px there, or a sliver; they are
//       tested at the sample nearest their centre line), cover no samples: they attenuate what is
//       behind them as Eq. 13.5 does.
//     - independent: Eq. 13.5 front to back, C += T A I, T *= 1 - A; done once T < FF_TILE_DONE_T.
//       With a per-pixel limit K, fragments after the first K are merged into one layer behind them.
//     zbuffer keeps the nearest fragment, wboit accumulates McGuire & Bavoil's weighted average (order
//     matters to neither); unsorted is independent visibility in submission order (its key).
// A tile whose pixels are all done skips its remaining entries. Finally the hair is composited over
// the hairless layer, and that over the background.
//
// On lavapipe a workgroup runs as one coroutine per SIMD chunk of 8 invocations, and each barrier is a
// suspension point: LLVM keeps the values live across it in the coroutine's frame (memory) and
// recomputes cheap ones after it. So the invocation index comes from the subgroup (gl_LocalInvocation*
// were rederived with per-lane divisions in every iteration), and no float is converted to an int
// lane by lane (floor_int, span_bits). README "Strand visibility" has the measurements.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"
#include "coverage.glsl"
#include "coverage_mask.glsl"

layout(local_size_x = FF_STRAND_TILE * FF_STRAND_TILE) in;
layout(set = 0, binding = FF_B_TILE_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_TILE_SEGMENTS, std430) readonly buffer Segments { GpuDrawSegment segments[]; };
layout(set = 0, binding = FF_B_TILE_INTENSITY, std430) readonly buffer Intensity { vec4 intensity[]; };  // hair_shade.comp: rgb, opacity
layout(set = 0, binding = FF_B_TILE_SURF_COLOR, std430) readonly buffer SurfColor { vec4 surface_color[]; };
layout(set = 0, binding = FF_B_TILE_SURF_DEPTH, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = FF_B_TILE_COUNTS, std430) readonly buffer Counts { uint counts[]; };
layout(set = 0, binding = FF_B_TILE_OFFSETS, std430) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = FF_B_TILE_ENTRIES, std430) readonly buffer Entries { uvec2 entries[]; };  // sorted (strand_sort.comp)
layout(set = 0, binding = FF_B_TILE_OUT_COLOR, std430) writeonly buffer OutColor { vec4 out_color[]; };
layout(set = 0, binding = FF_B_TILE_OUT_DEPTH, std430) writeonly buffer OutDepth { float out_depth[]; };
layout(set = 0, binding = FF_B_TILE_STATS, std430) buffer Stats { uint stats[]; };
layout(set = 0, binding = FF_B_TILE_REDO, std430) buffer Redo { uint redo[]; };  // FF_TILES_* (ff_shared.h)
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

#include "strand_geometry.glsl"
#include "strand_raster.glsl"

const uint GROUP = FF_STRAND_TILE * FF_STRAND_TILE;

// One batch's fragments: depth, packHalf2x16(I.rg), packHalf2x16(I.b, A x opacity), mask (two words).
shared float sh_depth[FF_TILE_FRAGMENTS];
shared uvec4 sh_frag[FF_TILE_FRAGMENTS];
// Where a batch's fragments are: entry e's are stored from sh_first[e] on, one per bit of sh_pixels[e]
// (the tile's pixels where it left one), in pixel order; sh_entries[p] holds a bit for each entry that
// left one at pixel p (entry order is bit order), so that a pixel visits only its own fragments.
shared uint sh_first[FF_TILE_BATCH];
shared uvec2 sh_pixels[FF_TILE_BATCH];
// Which entry each invocation builds the fragments of (step 1's second half): the batch's entries by their
// candidate count, most first, so that the invocations of one SIMD chunk have about as many candidates each
// (a chunk runs its loop as long as its busiest lane). sh_class counts the entries of each class
// (touch_class), sh_cand holds each entry's candidate pixels.
shared uint sh_order[FF_TILE_BATCH];
shared uint sh_class[8];
shared uvec2 sh_cand[FF_TILE_BATCH];
shared uint sh_entries[2 * GROUP];
shared float sh_zs[GROUP];                   // the hairless depth of the tile's pixels
shared uint sh_sum[GROUP];                   // per subgroup: fragment counts, then live pixels
shared uint sh_stop;                         // the batch's length
shared uint sh_done[2];                      // bit p: nothing behind what pixel p has matters any more
shared uint sh_behind[2];                    // bit p: a later entry reaches pixel p after it was done


// Bounds (lo, hi) of a cap's five points, and whether such bounds meet pixel square [p, p + 1].
vec4 cap_bounds(vec2 a, vec2 b, vec2 c, vec2 d, vec2 e) {
    return vec4(min(min(min(a, b), min(c, d)), e), max(max(max(a, b), max(c, d)), e));
}
bool box_meets_pixel(vec4 box, vec2 p) { return all(lessThanEqual(box.xy, p + 1.0)) && all(greaterThanEqual(box.zw, p)); }

// The pixels of the tile (bit y * 8 + x) within [lo, hi] whose squares may meet the footprint, row by row: the
// footprint lies within r.reach of the centre line segment, so a square meets it only if its centre is within
// reach plus the square's own half extent, across and along; in each row such centres form an interval of x
// (two slabs). Conservative by a thousandth of a pixel.
uvec2 touch_mask(SegmentRaster r, ivec2 origin, ivec2 lo, ivec2 hi) {
    const float BIG = 1e9;
    // A pixel square reaches (|a.x| + |a.y|) / 2 from its centre across and along the segment.
    float reach = r.reach + 0.5 * (abs(r.a.x) + abs(r.a.y)) + 1e-3;
    vec2 o = vec2(origin) + 0.5 - r.s0.xy;  // pixel (0, 0)'s centre relative to s0
    uvec2 m = uvec2(0u);
    for (int y = 0; y < FF_STRAND_TILE; ++y) {
        float dy = o.y + float(y);
        // Across: |a.x dy - a.y u| <= reach; along: -reach <= a.x u + a.y dy <= slen + reach (u: x offset).
        float c1 = r.a.x * dy, c2 = r.a.y * dy;
        float l1 = -BIG, h1 = BIG, l2 = -BIG, h2 = BIG;
        if (abs(r.a.y) > 1e-6) {
            float u0 = (c1 - reach) / r.a.y, u1 = (c1 + reach) / r.a.y;
            l1 = min(u0, u1);
            h1 = max(u0, u1);
        } else if (abs(c1) > reach) {
            l1 = BIG;
        }
        if (abs(r.a.x) > 1e-6) {
            float u0 = (-reach - c2) / r.a.x, u1 = (r.slen + reach - c2) / r.a.x;
            l2 = min(u0, u1);
            h2 = max(u0, u1);
        } else if (c2 < -reach || c2 > r.slen + reach) {
            l2 = BIG;
        }
        // Pixel x's centre offset is o.x + x: x in [ceil(lo_u - o.x), floor(hi_u - o.x)].
        ivec2 xr = floor_int(vec2(-(max(l1, l2) - o.x), min(h1, h2) - o.x));
        int xl = max(-xr.x, lo.x), xh = min(xr.y, hi.x);
        uint bits = xl <= xh && y >= lo.y && y <= hi.y ? (0xffu >> uint(7 - xh)) & (0xffu << uint(xl)) : 0u;
        if (y < 4) m.x |= bits << uint(8 * y); else m.y |= bits << uint(8 * (y - 4));
    }
    return m;
}

// An entry's place in the batch's order by candidates: class 0 for 7 or more candidate pixels, ..., class 6 for
// one, class 7 for none.
uint touch_class(uint touch) { return touch == 0u ? 7u : 7u - min(touch, 7u); }

// Writes pixel pix: the premultiplied hair-and-surface colour P over the background, and its depth.
void write_pixel(uint pix, vec4 P, float depth) {
    vec4 bg = frame.background;
    out_color[pix] = vec4(P.rgb + (1.0 - P.a) * bg.rgb * bg.a, P.a + (1.0 - P.a) * bg.a);
    out_depth[pix] = depth;
}

void main() {
    GpuCamera cam = frame.camera;
    uint tid = gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID;
    // The first run resolves every tile of the band; the redo run the tiles the first listed.
    const bool redo_run = pc.mode == FF_TILES_REDO;
    const uint listed = gl_WorkGroupID.y * FF_REDO_ROW + gl_WorkGroupID.x;
    if (redo_run && listed >= redo[FF_REDO_COUNT]) return;  // the last row of the grid is partly empty
    uint t = redo_run ? redo[FF_REDO_LIST + listed] : (gl_WorkGroupID.y + pc.row0) * pc.tiles_x + gl_WorkGroupID.x;
    // (The first run's tile comes from the workgroup's id: no per-lane division that lavapipe would redo after
    // every barrier.)
    uvec2 tile = redo_run ? uvec2(t % pc.tiles_x, t / pc.tiles_x) : uvec2(gl_WorkGroupID.x, gl_WorkGroupID.y + pc.row0);
    ivec2 origin = ivec2(tile * FF_STRAND_TILE);
    uvec2 px = tile * FF_STRAND_TILE + uvec2(tid % FF_STRAND_TILE, tid / FF_STRAND_TILE);
    bool inside = px.x < cam.size.x && px.y < cam.size.y;
    uint pix = px.y * cam.size.x + px.x;
    const float INF = uintBitsToFloat(0x7f800000u);
    float zs = inside ? surface_depth[pix] : 0.0;

    uint start = offsets[t] - pc.base;
    // A tile row with more entries than the buffer holds lost its last ones in binning (counted there).
    uint n = min(counts[t], start < pc.capacity ? pc.capacity - start : 0u);
    // The entries in order so far (strand_sort.comp): the first run's sort orders the front `prefix` only.
    const bool sorted = pc.method == FF_HAIR_BLEND || pc.method == FF_HAIR_UNSORTED;
    const uint limit = sorted && !redo_run ? tile_prefix(n, pc.prefix) : n;
    if (n == 0u) {
        // No hair here: the hairless layer over the background, without the workgroup's set-up and
        // barriers (n is the same for the whole workgroup). Most of a frame's tiles are such.
        if (inside) write_pixel(pix, surface_color[pix], zs);
        return;
    }
    sh_zs[tid] = zs;
    sh_entries[2u * tid] = 0u;
    sh_entries[2u * tid + 1u] = 0u;
    if (tid < 2u) {
        sh_done[tid] = 0u;
        sh_behind[tid] = 0u;
    }
    if (tid < 8u) sh_class[tid] = 0u;
    barrier();
    if (!inside) atomicOr(sh_done[tid >> 5u], 1u << (tid & 31u));

    // Per-pixel state.
    vec3 C = vec3(0.0);   // premultiplied hair colour accumulated so far
    float W = 0.0;        // mask: hair weight so far
    float T = 1.0;        // independent: transmittance; mask: that of translucent fragments
    uvec2 covered = uvec2(0u);
    uint kept = 0u;                                         // independent: fragments blended exactly
    float tail_t = 1.0, tail_w = 0.0;                       // the merged tail (beyond max_per_pixel)
    vec3 tail_c = vec3(0.0);
    float near_d = INF;                                     // nearest hair fragment
    vec3 z_I = vec3(0.0);                                   // zbuffer: its intensity
    vec3 wb_c = vec3(0.0);                                  // wboit
    float wb_w = 0.0;
    bool done = !inside;
    uint n_frag = 0u, n_culled = 0u, n_hidden = 0u, n_done = 0u;
    const bool mask_vis = pc.visibility == FF_VIS_MASK && pc.method == FF_HAIR_BLEND;
    const bool may_stop = pc.method == FF_HAIR_BLEND || pc.method == FF_HAIR_UNSORTED;

    barrier();

    bool tile_done = false;
    bool more_behind = false;  // mask: hair reaches the pixel behind what filled its samples
    uint batches = 0u;
    uint b = 0u;
    while (b < limit) {
        // 1. Fragments: invocation e builds entry b + e's footprint and counts the pixels it may touch.
        uint e = tid;
        bool was_done = done;
        uvec2 done_bits = uvec2(sh_done[0], sh_done[1]);
        // (The footprint is built again after the barriers below rather than kept live across them.)
        bool have;
        // The pixels to visit, as a mask (touch_mask, less those already done), so that the costly body below
        // runs once per candidate: lanes of a SIMD chunk share its iterations, and the body costs the same for
        // one active lane as for eight.
        uvec2 cand = uvec2(0u);
        uvec2 behind = uvec2(0u);  // done pixels that this entry reaches
        {
            SegmentRaster r;
            have = e < FF_TILE_BATCH && b + e < n && segment_raster(entries[start + b + e].y, r);
            if (have) {
                vec2 flo, fhi;
                footprint_bounds(r.f, flo, fhi);
                ivec2 lo = max(floor_int(flo) - origin, ivec2(0));
                ivec2 hi = min(floor_int(fhi) - origin, ivec2(FF_STRAND_TILE - 1));
                cand = touch_mask(r, origin, lo, hi);
                behind = cand & done_bits;
                cand &= ~done_bits;
            }
        }
        uint touch = uint(bitCount(cand.x) + bitCount(cand.y));
        // Exclusive prefix of the counts over the batch (subgroups in order): where each entry's
        // fragments go. The batch ends before the first entry that would overflow the fragment store
        // (the rest is the next batch's; entry 0 always fits: FF_TILE_FRAGMENTS >= GROUP).
        uint incl = subgroupInclusiveAdd(touch);
        if (gl_SubgroupInvocationID == gl_SubgroupSize - 1u) sh_sum[gl_SubgroupID] = incl;
        if (tid == 0u) sh_stop = min(uint(FF_TILE_BATCH), limit - b);
        const uint cls = touch_class(touch);
        const uint rank = atomicAdd(sh_class[cls], 1u);  // (the order within a class does not matter)
        barrier();
        uint first = incl - touch;
        for (uint g = 0u; g < gl_SubgroupID; ++g) first += sh_sum[g];
        if (have && first + touch > FF_TILE_FRAGMENTS) atomicMin(sh_stop, e);
        uint place = rank;
        for (uint c = 0u; c < cls; ++c) place += sh_class[c];
        sh_order[place] = tid;
        sh_first[tid] = first;
        sh_cand[tid] = cand;
        barrier();
        uint m = sh_stop;
        if (tid < 8u) sh_class[tid] = 0u;  // (read before the barrier above; counted again after the next)
        // This invocation now builds the fragments of entry `e` of the order, from its candidates.
        e = sh_order[tid];
        cand = sh_cand[e];
        first = sh_first[e];
        uvec2 left = uvec2(0u);    // pixels where this entry left a fragment
        uint k = 0u;
        if (cand != uvec2(0u) && e < m) {
            SegmentRaster r;
            segment_raster(entries[start + b + e].y, r);
            // The caps' bounds: a cap is evaluated only at the pixels it may reach (one or two at a strand's end).
            vec4 cap0_box = cap_bounds(r.f.q3, r.f.c00, r.f.c01, r.f.c02, r.f.q0);
            vec4 cap1_box = cap_bounds(r.f.q1, r.f.c10, r.f.c11, r.f.c12, r.f.q2);
            // Intensity and opacity in one load per end (hair_shade.comp).
            vec4 J0 = intensity[r.i0], J1 = intensity[r.i1];
            vec3 I0 = J0.rgb, I1 = J1.rgb;
            float o0 = J0.a, o1 = J1.a;
            while (cand != uvec2(0u)) {
                {
                    uint p = cand.x != 0u ? uint(findLSB(cand.x)) : 32u + uint(findLSB(cand.y));
                    if (cand.x != 0u) cand.x &= cand.x - 1u; else cand.y &= cand.y - 1u;
                    int x = int(p & 7u), y = int(p >> 3u);
                    vec2 pxl = vec2(origin + ivec2(x, y));
                    Footprint f = r.f;
                    f.cap0 = f.cap0 && box_meets_pixel(cap0_box, pxl);
                    f.cap1 = f.cap1 && box_meets_pixel(cap1_box, pxl);
                    float A;
                    if (pc.method == FF_HAIR_ZBUFFER) {
                        // Aliased z-buffer hair: covered, fully and opaquely, when the pixel's centre is
                        // within half a pixel of the centre line.
                        vec2 rel = pxl + 0.5 - r.s0.xy;
                        float along = dot(rel, r.a);
                        A = abs(dot(rel, vec2(-r.a.y, r.a.x))) <= 0.5 && along >= 0.0 && along < r.slen ? 1.0 : 0.0;
                    } else {
                        A = footprint_coverage(f, pxl);
                    }
                    if (!(A > 0.0)) continue;
                    float tt = segment_param(r, pxl + 0.5);
                    float depth = length(mix(r.P0.xyz, r.P1.xyz, tt) - cam.eye.xyz);
                    if (depth >= sh_zs[p]) {
                        n_culled++;
                        continue;
                    }
                    vec3 I = mix(I0, I1, tt);
                    float opacity = mix(o0, o1, tt);
                    float a = A * opacity;
                    uvec2 mask = uvec2(0u);
                    bool thin = false;
                    if (mask_vis) {
                        mask = quad_mask(f.q0 - pxl, f.q1 - pxl, f.q2 - pxl, f.q3 - pxl);
                        if (f.cap0) mask |= pentagon_mask(f.q3 - pxl, f.c00 - pxl, f.c01 - pxl, f.c02 - pxl, f.q0 - pxl);
                        if (f.cap1) mask |= pentagon_mask(f.q1 - pxl, f.c10 - pxl, f.c11 - pxl, f.c12 - pxl, f.q2 - pxl);
                        if (mask == uvec2(0u)) {
                            // Thinner than the sample spacing: the sample nearest the centre line.
                            float along = clamp(dot(pxl + 0.5 - r.s0.xy, r.a), 0.0, r.slen);
                            mask = nearest_sample(clamp(r.s0.xy + along * r.a - pxl, vec2(0.0), vec2(0.999)));
                            thin = true;
                        }
                    }
                    // The sign marks fragments that cover no samples of their own (translucent, or
                    // thinner than the samples: a sliver of a neighbouring segment must not take a
                    // sample from the fragment that really covers it).
                    // Pixels are visited in index order, so the k-th fragment is at the k-th bit of `left`.
                    uint slot = first + k++;
                    sh_depth[slot] = opacity < 1.0 || thin ? -depth : depth;
                    sh_frag[slot] = uvec4(packHalf2x16(I.rg), packHalf2x16(vec2(I.b, a)), mask);
                    if (p < 32u) left.x |= 1u << p; else left.y |= 1u << (p - 32u);
                    atomicOr(sh_entries[2u * p + (e >> 5u)], 1u << (e & 31u));
                }
            }
        }
        sh_pixels[e] = left;
        if (tid >= m) behind = uvec2(0u);  // (the next batch takes this entry)
        if (behind.x != 0u) atomicOr(sh_behind[0], behind.x);
        if (behind.y != 0u) atomicOr(sh_behind[1], behind.y);
        barrier();

        // 2. Visibility: this pixel's fragments, in entry order.
        uvec2 here = uvec2(sh_entries[2u * tid], sh_entries[2u * tid + 1u]);
        sh_entries[2u * tid] = 0u;  // (only this invocation reads its pixel's words)
        sh_entries[2u * tid + 1u] = 0u;
        // The pixels before this one, whose fragments an entry stored before this pixel's.
        uvec2 before = tid < 32u ? uvec2((1u << tid) - 1u, 0u) : uvec2(0xffffffffu, (1u << (tid - 32u)) - 1u);
        while (!done && here != uvec2(0u)) {
            uint eo = here.x != 0u ? uint(findLSB(here.x)) : 32u + uint(findLSB(here.y));
            if (here.x != 0u) here.x &= here.x - 1u; else here.y &= here.y - 1u;
            uvec2 px_e = sh_pixels[eo] & before;
            uint fi = sh_first[eo] + uint(bitCount(px_e.x) + bitCount(px_e.y));
            float depth = sh_depth[fi];
            bool translucent = depth < 0.0;  // or thinner than the samples
            depth = abs(depth);
            uvec4 fr = sh_frag[fi];
            vec4 E = vec4(unpackHalf2x16(fr.x), unpackHalf2x16(fr.y));
            float a = E.w;
            n_frag++;
            if (pc.method == FF_HAIR_ZBUFFER) {
                if (depth < near_d) z_I = E.rgb;
                near_d = min(near_d, depth);
                continue;
            }
            near_d = min(near_d, depth);
            if (pc.method == FF_HAIR_WBOIT) {
                // McGuire & Bavoil's weight (their Eq. 9) on the distance along the ray.
                float w = clamp(0.03 / (1e-5 + pow(depth / 200.0, 4.0)), 1e-2, 3e3);
                wb_c += w * a * E.rgb;
                wb_w += w * a;
                T *= 1.0 - a;
                continue;
            }
            if (mask_vis) {
                uvec2 m = fr.zw;
                uvec2 fresh = m & ~covered;
                if (fresh == uvec2(0u)) {
                    n_hidden++;
                    continue;
                }
                float w = a * T * float(bitCount(fresh.x) + bitCount(fresh.y)) / float(bitCount(m.x) + bitCount(m.y));
                C += w * E.rgb;
                W += w;
                if (translucent)
                    T *= 1.0 - a;
                else
                    covered |= fresh;
                if (covered == uvec2(0xffffffffu)) {
                    done = true;
                    n_done++;
                }
                continue;
            }
            // Independent (Eq. 13.5) front to back, with the per-pixel limit's merged tail.
            if (kept < pc.max_per_pixel) {
                kept++;
                C += T * a * E.rgb;
                T *= 1.0 - a;
                if (T < FF_TILE_DONE_T) {
                    done = true;
                    n_done++;
                }
            } else {
                tail_t *= 1.0 - a;
                tail_c += a * E.rgb;
                tail_w += a;
            }
        }
        if (done && here != uvec2(0u)) more_behind = true;  // this batch has more for the pixel
        if (done && !was_done) atomicOr(sh_done[tid >> 5u], 1u << (tid & 31u));
        b += m;
        batches++;
        // Is every pixel of the tile done?
        bool any_live = subgroupAny(!done);
        barrier();  // every invocation has read the batch; sh_sum is free
        if (subgroupElect()) sh_sum[gl_SubgroupID] = any_live ? 1u : 0u;
        barrier();
        uint live = 0u;
        for (uint g = 0u; g < gl_NumSubgroups; ++g) live |= sh_sum[g];
        barrier();
        if (live == 0u && may_stop) {
            tile_done = b < n;
            break;
        }
    }

    // The sorted front ran out before every pixel was done: the tile is listed for the redo run (its sort is
    // finished, then it is resolved again from the front) and writes nothing now.
    if (b < n && !tile_done) {
        if (tid == 0u) {
            uint slot = atomicAdd(redo[FF_REDO_COUNT], 1u);
            redo[FF_REDO_LIST + slot] = t;  // at most one slot per tile of the band: the buffer holds every tile
            atomicMax(redo[0], min(slot + 1u, FF_REDO_ROW));
            atomicMax(redo[1], slot / FF_REDO_ROW + 1u);
            atomicAdd(stats[FF_STAT_TILES_REDONE], 1u);
        }
        return;
    }

    // Counters: one atomic per subgroup.
    uint sum_frag = subgroupAdd(n_frag), sum_culled = subgroupAdd(n_culled), sum_hidden = subgroupAdd(n_hidden);
    uint sum_done = subgroupAdd(n_done);
    if (subgroupElect()) {
        if (sum_frag > 0u) atomicAdd(stats[FF_STAT_FRAGMENTS], sum_frag);
        if (sum_culled > 0u) atomicAdd(stats[FF_STAT_DEPTH_CULLED], sum_culled);
        if (sum_hidden > 0u) atomicAdd(stats[FF_STAT_HIDDEN], sum_hidden);
        if (sum_done > 0u) atomicAdd(stats[FF_STAT_PIXELS_DONE], sum_done);
    }
    if (tid == 0u && tile_done) atomicAdd(stats[FF_STAT_TILES_DONE], 1u);
    if (tid == 0u && batches > 0u) atomicAdd(stats[FF_STAT_BATCHES], batches);
    if (!inside) return;

    vec4 B = surface_color[pix];
    vec4 P;
    if (pc.method == FF_HAIR_ZBUFFER) {
        P = near_d < INF ? vec4(z_I, 1.0) : B;
    } else if (pc.method == FF_HAIR_WBOIT) {
        P = wb_w > 0.0 ? T * B + (1.0 - T) * vec4(wb_c / wb_w, 1.0) : B;
    } else if (mask_vis) {
        // The weights are exact areas, and W sums what the masks saw. When every sample is covered, what
        // lies between them is what is behind: more hair if any reaches the pixel (a later entry of the
        // tile, or one the tile's early stop skipped), and then the hair's weights are normalized; the
        // surface if none does (one strand over 94% of a pixel and all its samples is alpha 0.94).
        // Weights summing past 1 (overlaps the samples missed) are normalized too.
        bool full = covered == uvec2(0xffffffffu);
        more_behind = more_behind || tile_done || (sh_behind[tid >> 5u] & (1u << (tid & 31u))) != 0u;
        if (W > 1.0 || (full && more_behind && W > 0.0)) {
            C /= W;
            W = 1.0;
        }
        P = vec4(C, W) + (1.0 - W) * B;
    } else {
        if (tail_w > 0.0) {
            float A = 1.0 - tail_t;
            C += T * A * (tail_c / tail_w);
            T *= tail_t;
            atomicAdd(stats[FF_STAT_PIXEL_OVERFLOW], 1u);
        }
        P = vec4(C, 1.0 - T) + T * B;
    }
    // Unsorted keys are submission ranks, not distances: its depth is the surface's (as with lists).
    write_pixel(pix, P, pc.method == FF_HAIR_UNSORTED ? zs : min(zs, near_d));
}
