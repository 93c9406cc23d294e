#version 460
// Strand binning (tiled visibility, README "Strand visibility"): one thread per draw-list segment. The
// segment's footprint (strand_raster.glsl) is tested against every FF_STRAND_TILE-pixel tile that its
// bounds touch (a tile counts when its centre is within the footprint's reach plus half the tile's
// diagonal of the segment's centre line). FF_BIN_COUNT adds one to each such tile's count; after
// strand_scan.comp has turned the counts into offsets, FF_BIN_WRITE stores (depth key, segment) at the
// tile's next slot, for the tiles of the band's rows only (strand_sort.comp then sorts each tile). Both walks make the same decisions (the same
// code on the same inputs), so a tile's range is filled exactly.
// A tile whose hairless surface lies wholly in front of the segment (tile_depth.comp) gets no entry: every
// fragment there would be behind the surface.
// The key orders the tile's entries front to back: the view depth of the point of the segment nearest
// the tile's centre (for unsorted blending, the reverse submission order).
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"
#include "coverage.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_BINNING_POINTS, std430) readonly buffer Points { vec4 points[]; };
layout(set = 0, binding = FF_B_BINNING_SEGMENTS, std430) readonly buffer Segments { GpuDrawSegment segments[]; };
layout(set = 0, binding = FF_B_BINNING_CURSOR, std430) buffer Cursor { uint cursor[]; };  // counts (COUNT) or next slots (WRITE)
layout(set = 0, binding = FF_B_BINNING_ENTRIES, std430) writeonly buffer Entries { uvec2 entries[]; };
layout(set = 0, binding = FF_B_BINNING_STATS, std430) buffer Stats { uint stats[]; };
layout(set = 0, binding = FF_B_BINNING_TILE_SETS, std430) buffer TileSets { uint tile_sets[]; };  // FF_TILE_SET_*
layout(set = 0, binding = FF_B_BINNING_TILE_FAR, std430) readonly buffer TileFar { float tile_far[]; };  // tile_depth.comp
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

#include "strand_geometry.glsl"
#include "strand_raster.glsl"

// Distance from point p to the segment a -> b (unit direction d, length len).
float segment_distance(vec2 p, vec2 a, vec2 d, float len) {
    vec2 rel = p - a;
    float t = clamp(dot(rel, d), 0.0, len);
    return length(rel - t * d);
}

// How near the segment's centre line comes to the eye. strand_tile.comp takes a fragment's depth on the
// centre line, so no fragment of the segment is nearer; the margin covers the two computations' rounding.
float nearest_depth(vec3 P0, vec3 P1, vec3 eye) {
    vec3 d = P1 - P0;
    float l2 = dot(d, d);
    float t = l2 > 0.0 ? clamp(dot(eye - P0, d) / l2, 0.0, 1.0) : 0.0;
    return length(P0 + t * d - eye) * (1.0 - 1e-5);
}

// The write walk's entry for segment s in tile (tx, ty): its depth key at the tile's next slot. e0 = P0 - eye,
// dP = P1 - P0; s0 the screen end, a / slen the unit screen direction and length (as segment_raster builds them).
void write_entry(uint s, int tx, int ty, vec3 e0, vec3 dP, vec3 s0, vec3 s1, vec2 a, float slen, inout uint dropped) {
    const float T = float(FF_STRAND_TILE);
    vec2 centre = (vec2(tx, ty) + 0.5) * T;
    // View depth, not distance: two points on one pixel's ray order alike by either, but over a tile the
    // distance varies with the position across the image (by 1.6% of the lateral offset per pixel at 1000
    // units), the view depth only with the strand's own slope.
    float key = dot(e0 + screen_param(s0, s1, a, slen, centre) * dP, frame.camera.forward.xyz);
    uint tile = uint(ty) * pc.tiles_x + uint(tx);
    uint k = pc.method == FF_HAIR_UNSORTED ? pc.segment_count - s : floatBitsToUint(key);
    uint slot = atomicAdd(cursor[tile], 1u) - pc.base;
    if (slot < pc.capacity)
        entries[slot] = uvec2(k, s);
    else
        dropped++;
}

// Both walks: the tiles whose centre is within the footprint's reach plus half a tile's diagonal of the
// centre line. The count walk counts them and leaves the set in tile_sets[s]; the write walk writes them
// (for the band's rows), from that set where it holds them without building the footprint again.
void bin_segment(uint s, inout uint dropped, inout uint occluded) {
    GpuCamera cam = frame.camera;
    if (pc.mode == FF_BIN_WRITE) {
        uint set = tile_sets[s];
        if (set == FF_TILE_SET_NONE) return;
        if ((set & FF_TILE_SET_BIT) != 0u) {
            // The ends as segment_raster projects them.
            uint ip, i0, i1, in_;
            draw_points(segments[s], ip, i0, i1, in_);
            vec3 P0 = points[i0].xyz, P1 = points[i1].xyz;
            vec3 s0 = camera_project(cam, P0), s1 = camera_project(cam, P1);
            vec2 a = screen_dir(s0.xy, s1.xy, vec2(1.0, 0.0));
            float slen = length(s1.xy - s0.xy);
            int tx0 = int((set >> 9u) & 0x7ffu), ty0 = int((set >> 20u) & 0x7ffu);
            for (uint bits = set & 0x1ffu; bits != 0u; bits &= bits - 1u) {
                uint bi = uint(findLSB(bits));
                int ty = ty0 + int(bi / 3u), tx = tx0 + int(bi % 3u);
                if (ty < int(pc.row0) || ty >= int(pc.row1)) continue;
                write_entry(s, tx, ty, P0 - cam.eye.xyz, P1 - P0, s0, s1, a, slen, dropped);
            }
            return;
        }
    }
    SegmentRaster r;
    if (!segment_raster(s, r)) {
        if (pc.mode == FF_BIN_COUNT) tile_sets[s] = FF_TILE_SET_NONE;
        return;
    }
    vec2 lo, hi;
    footprint_bounds(r.f, lo, hi);
    const float T = float(FF_STRAND_TILE);
    ivec2 tlo = floor_int(lo / T), thi = floor_int(hi / T);
    int tx0 = max(tlo.x, 0), tx1 = min(thi.x, int(pc.tiles_x) - 1);
    int ty0 = max(tlo.y, 0), ty1 = min(thi.y, int(pc.tiles_y) - 1);
    const bool compact = tx1 - tx0 < 3 && ty1 - ty0 < 3 && tx0 < 2048 && ty0 < 2048;  // (11 bits each)
    if (pc.mode == FF_BIN_WRITE) {
        ty0 = max(ty0, int(pc.row0));
        ty1 = min(ty1, int(pc.row1) - 1);
    }
    uint set = 0u;
    if (tx0 <= tx1 && ty0 <= ty1) {
        float reach = r.reach + 0.70711 * T;
        vec3 e0 = r.P0.xyz - cam.eye.xyz, dP = r.P1.xyz - r.P0.xyz;
        float near = nearest_depth(r.P0.xyz, r.P1.xyz, cam.eye.xyz);
        for (int ty = ty0; ty <= ty1; ++ty) {
            for (int tx = tx0; tx <= tx1; ++tx) {
                vec2 centre = (vec2(tx, ty) + 0.5) * T;
                if (segment_distance(centre, r.s0.xy, r.a, r.slen) > reach) continue;
                uint tile = uint(ty) * pc.tiles_x + uint(tx);
                if (near >= tile_far[tile]) {
                    if (pc.mode == FF_BIN_COUNT) occluded++;
                    continue;
                }
                if (pc.mode == FF_BIN_COUNT) {
                    atomicAdd(cursor[tile], 1u);
                    set |= 1u << uint(3 * (ty - ty0) + (tx - tx0));  // (meaningful when compact)
                    continue;
                }
                write_entry(s, tx, ty, e0, dP, r.s0, r.s1, r.a, r.slen, dropped);
            }
        }
    }
    if (pc.mode == FF_BIN_COUNT)
        tile_sets[s] = set == 0u ? FF_TILE_SET_NONE
                       : compact ? FF_TILE_SET_BIT | (uint(ty0) << 20u) | (uint(tx0) << 9u) | set
                                 : FF_TILE_SET_WALK;
}

void main() {
    uint dropped = 0u, occluded = 0u;
    // Grid-stride loop: dispatches are capped at 65535 groups.
    for (uint s = gl_GlobalInvocationID.x; s < pc.segment_count; s += gl_NumWorkGroups.x * FF_LINEAR_GROUP)
        bin_segment(s, dropped, occluded);
    if (dropped > 0u) atomicAdd(stats[FF_STAT_ENTRY_OVERFLOW], dropped);
    if (occluded > 0u) atomicAdd(stats[FF_STAT_ENTRIES_OCCLUDED], occluded);
}
