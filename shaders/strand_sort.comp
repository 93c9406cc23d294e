#version 460
// Tile sort (tiled visibility, README "Strand visibility"): one invocation per tile sorts the tile's
// entries by (key, segment), ascending, in place (heapsort); the segment breaks ties, so the order
// does not depend on how the binning's atomics interleaved.
// (A pass of its own: sorting inside strand_tile.comp, one invocation writing while the others wait,
// made lavapipe compile that shader's every read of the entries twice as slowly.)
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_SORT_COUNTS, std430) readonly buffer Counts { uint counts[]; };
layout(set = 0, binding = FF_B_SORT_OFFSETS, std430) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = FF_B_SORT_ENTRIES, std430) buffer Entries { uvec2 entries[]; };
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

bool after(uvec2 a, uvec2 b) { return a.x > b.x || (a.x == b.x && a.y > b.y); }

// Restores the max-heap property below node i of the heap entries[start .. start + n).
void sift_down(uint start, uint i, uint n) {
    uvec2 v = entries[start + i];
    while (true) {
        uint c = 2u * i + 1u;
        if (c >= n) break;
        uvec2 cv = entries[start + c];
        if (c + 1u < n) {
            uvec2 rv = entries[start + c + 1u];
            if (after(rv, cv)) {
                c++;
                cv = rv;
            }
        }
        if (!after(cv, v)) break;
        entries[start + i] = cv;
        i = c;
    }
    entries[start + i] = v;
}

void main() {
    uint t = pc.row0 * pc.tiles_x + gl_GlobalInvocationID.x;
    if (t >= pc.row1 * pc.tiles_x) return;
    uint start = offsets[t] - pc.base;
    // A tile row with more entries than the buffer holds lost its last ones in binning (counted there).
    uint n = min(counts[t], start < pc.capacity ? pc.capacity - start : 0u);
    if (n < 2u) return;
    // Heapsort: in place, n log n comparisons whatever the input.
    for (uint i = n / 2u; i-- > 0u;) sift_down(start, i, n);
    for (uint end = n - 1u; end > 0u; --end) {
        uvec2 top = entries[start];
        entries[start] = entries[start + end];
        entries[start + end] = top;
        sift_down(start, 0u, end);
    }
}
