#version 460
// Tile offsets (tiled visibility): one workgroup turns the per-tile entry counts into exclusive
// offsets (each tile's entries are stored contiguously, in tile order) and writes, per tile row, the
// number of entries up to the row's end, from which the renderer cuts the frame into bands that fit
// the entry buffer. Counts the binned entries and the tiles that have any.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"

layout(local_size_x = FF_SCAN_GROUP) in;
layout(set = 0, binding = FF_B_SCAN_COUNTS, std430) readonly buffer Counts { uint counts[]; };
layout(set = 0, binding = FF_B_SCAN_OFFSETS, std430) writeonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = FF_B_SCAN_CURSOR, std430) writeonly buffer Cursor { uint cursor[]; };
layout(set = 0, binding = FF_B_SCAN_ROW_ENDS, std430) writeonly buffer RowEnds { uint row_ends[]; };
layout(set = 0, binding = FF_B_SCAN_STATS, std430) buffer Stats { uint stats[]; };
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

shared uint partial[FF_SCAN_GROUP];

void main() {
    uint tid = gl_LocalInvocationIndex;
    uint n = pc.tiles_x * pc.tiles_y;
    uint chunk = (n + FF_SCAN_GROUP - 1u) / FF_SCAN_GROUP;
    uint begin = min(tid * chunk, n), end = min(begin + chunk, n);
    uint sum = 0u, occupied = 0u;
    for (uint i = begin; i < end; ++i) {
        sum += counts[i];
        occupied += counts[i] > 0u ? 1u : 0u;
    }
    partial[tid] = sum;
    barrier();
    if (tid == 0u) {
        uint run = 0u;
        for (uint i = 0u; i < FF_SCAN_GROUP; ++i) {
            uint v = partial[i];
            partial[i] = run;
            run += v;
        }
        stats[FF_STAT_TILE_ENTRIES] = run;
    }
    barrier();
    uint run = partial[tid];
    for (uint i = begin; i < end; ++i) {
        offsets[i] = run;
        cursor[i] = run;
        run += counts[i];
        if ((i + 1u) % pc.tiles_x == 0u) row_ends[(i + 1u) / pc.tiles_x - 1u] = run;
    }
    atomicAdd(stats[FF_STAT_TILES], occupied);
}
