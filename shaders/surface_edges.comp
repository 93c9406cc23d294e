#version 460
// Surface edges (README "Surfaces"): after the surface pass has sampled every pixel once, lists the pixels whose
// sample differs from one of its four neighbours' by more than a threshold (ff_shared.h FF_EDGE_*): in coverage
// (a silhouette against the background), colour (a silhouette against another surface, a material's border, a
// hard shadow) or depth (a silhouette in front of a similar surface). The surface pass then samples only those
// spp x spp times (Whitted's adaptive supersampling, in its simplest form); every other pixel keeps its one
// sample, which its uniform neighbourhood says is the pixel's value to within the threshold.
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

layout(local_size_x = FF_TILE_X, local_size_y = FF_TILE_Y) in;
layout(set = 0, binding = FF_B_EDGES_COLOR, std430) readonly buffer Color { vec4 color[]; };
layout(set = 0, binding = FF_B_EDGES_DEPTH, std430) readonly buffer Depth { float depth[]; };
layout(set = 0, binding = FF_B_EDGES_LIST, std430) buffer List { uint list[]; };  // FF_EDGES_*

bool differs(vec4 c, float z, uint j) {
    vec4 d = abs(color[j] - c);
    if (d.a > FF_EDGE_CONTRAST || max(max(d.r, d.g), d.b) > FF_EDGE_COLOUR) return true;
    float zj = depth[j];
    // (Both infinite where both miss: the coverage test above has already told a miss from a hit.)
    return abs(zj - z) > FF_EDGE_DEPTH * min(zj, z);
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    uvec2 size = frame.camera.size.xy;
    if (px.x >= size.x || px.y >= size.y) return;
    uint i = px.y * size.x + px.x;
    vec4 c = color[i];
    float z = depth[i];
    bool edge = (px.x > 0u && differs(c, z, i - 1u)) || (px.x + 1u < size.x && differs(c, z, i + 1u)) ||
                (px.y > 0u && differs(c, z, i - size.x)) || (px.y + 1u < size.y && differs(c, z, i + size.x));
    if (!edge) return;
    uint slot = atomicAdd(list[FF_EDGES_COUNT], 1u);
    list[FF_EDGES_LIST + slot] = i;  // at most one slot per pixel: the buffer holds every pixel
    uint groups = slot / (FF_TILE_X * FF_TILE_Y) + 1u;
    atomicMax(list[0], min(groups, FF_REDO_ROW));
    atomicMax(list[1], (groups - 1u) / FF_REDO_ROW + 1u);
}
