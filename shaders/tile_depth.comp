#version 460
// Tile depth (tiled visibility, README "Strand visibility"): one invocation per FF_STRAND_TILE-pixel tile
// writes the farthest hairless depth (camera distance, surface.glsl) of the tile's pixels; infinite where
// any of them sees the background. strand_bin.comp bins no segment into a tile whose surface lies wholly
// in front of it: every fragment it would leave there is behind the surface (REYES's occlusion culling,
// against the hairless layer only).
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"

layout(local_size_x = FF_LINEAR_GROUP) in;
layout(set = 0, binding = FF_B_TILE_DEPTH_SURF_DEPTH, std430) readonly buffer SurfDepth { float surface_depth[]; };
layout(set = 0, binding = FF_B_TILE_DEPTH_FAR, std430) writeonly buffer TileFar { float tile_far[]; };
layout(push_constant) uniform PushBlock { GpuTilePush pc; };

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= pc.tiles_x * pc.tiles_y) return;
    uvec2 size = frame.camera.size.xy;
    uvec2 origin = uvec2(t % pc.tiles_x, t / pc.tiles_x) * FF_STRAND_TILE;
    uvec2 end = min(origin + FF_STRAND_TILE, size);
    float far = 0.0;
    for (uint y = origin.y; y < end.y; ++y)
        for (uint x = origin.x; x < end.x; ++x) far = max(far, surface_depth[y * size.x + x]);
    tile_far[t] = far;
}
