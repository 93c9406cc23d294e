#version 460
// Tile sort (tiled visibility, README "Strand visibility"): one invocation per tile puts the tile's entries in
// order by (key, segment), ascending, in place; the segment breaks ties, so the order does not depend on how the
// binning's atomics interleaved. The entries form a min-heap whose root is the tile's last entry (heap node h
// at position n - 1 - h): each extraction moves the smallest remaining entry to the front, so after k of them
// the first k entries are in order and the rest is still a heap. The first run (FF_TILES_FIRST) extracts only
// the front `prefix` entries of each tile; the redo run (FF_TILES_REDO, one invocation per workgroup, for the
// tiles strand_tile.comp listed) finishes the order. Either way the tile ends sorted exactly as a full sort.
// (A pass of its own: sorting inside strand_tile.comp, one invocation writing while the others wait,
// made lavapipe compile that shader's every read of the entries twice as slowly.)
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"

layout(local_size_x_id = 0) in;  // FF_LINEAR_GROUP tiles per group; 1 for the redo run
layout(constant_id = 0) const uint GROUP = FF_LINEAR_GROUP;
layout(set = 0, binding = FF_B_SORT_COUNTS, std430) readonly buffer Counts { uint counts[]; };
layout(set = 0, binding = FF_B_SORT_OFFSETS, std430) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = FF_B_SORT_ENTRIES, std430) buffer Entries { uvec2 entries[]; };
layout(set = 0, binding = FF_B_SORT_REDO, std430) readonly buffer Redo { uint redo[]; };
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

bool before(uvec2 a, uvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// The heap of `size` nodes over the tile's entries [start, start + n): node h at start + n - 1 - h.
// Restores the min-heap property below node h.
void sift_down(uint start, uint n, uint h, uint size) {
    const uint top = start + n - 1u;
    uvec2 v = entries[top - h];
    while (true) {
        uint c = 2u * h + 1u;
        if (c >= size) break;
        uvec2 cv = entries[top - c];
        if (c + 1u < size) {
            uvec2 rv = entries[top - c - 1u];
            if (before(rv, cv)) {
                c++;
                cv = rv;
            }
        }
        if (!before(cv, v)) break;
        entries[top - h] = cv;
        h = c;
    }
    entries[top - h] = v;
}

void main() {
    const bool redo_run = pc.mode == FF_TILES_REDO;
    uint t;
    if (redo_run) {
        const uint listed = gl_WorkGroupID.y * FF_REDO_ROW + gl_WorkGroupID.x;
        if (listed >= redo[FF_REDO_COUNT]) return;  // the last row of the grid is partly empty
        t = redo[FF_REDO_LIST + listed];
    } else {
        t = pc.row0 * pc.tiles_x + gl_GlobalInvocationID.x;
        if (t >= pc.row1 * pc.tiles_x) return;
    }
    uint start = offsets[t] - pc.base;
    // A tile row with more entries than the buffer holds lost its last ones in binning (counted there).
    uint n = min(counts[t], start < pc.capacity ? pc.capacity - start : 0u);
    if (n < 2u) return;
    const uint prefix = tile_prefix(n, pc.prefix);
    uint first = 0u, last = prefix;  // extractions [first, last): the smallest entries to positions first..
    if (redo_run) {
        first = prefix;
        last = n;
    } else {
        for (uint h = n / 2u; h-- > 0u;) sift_down(start, n, h, n);  // heapify: O(n)
    }
    for (uint i = first; i < last && i + 1u < n; ++i) {
        // The root (the smallest remaining) swaps with the heap's last node, at position i; the heap shrinks.
        uint size = n - i;
        uvec2 root = entries[start + n - 1u];
        entries[start + n - 1u] = entries[start + i];
        entries[start + i] = root;
        sift_down(start, n, 0u, size - 1u);
    }
}
