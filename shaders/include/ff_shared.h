// The GPU interface: every struct, binding number and workgroup size that crosses the C++/GLSL
// boundary is written once, here, and included by both sides. Layouts are std430 (storage
// buffers) and std140-compatible (uniform buffer): only vec4/mat4/uvec4 and scalar quadruples.
#ifndef FF_SHARED_H
#define FF_SHARED_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
namespace ff::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
using uint = uint32_t;
#define FF_STRUCT(name) struct alignas(16) name
#define FF_PUSH(name) struct name  // push constants: 4-byte fields, sized as the GLSL block
#else
#define FF_STRUCT(name) struct name
#define FF_PUSH(name) struct name
#endif

#define FF_MAX_LIGHTS 8
#define FF_LIGHT_DIRECTIONAL 0u
#define FF_LIGHT_SPOT 1u

// Hair methods (RenderSettings::method). The strand pass and the resolve run for all but the
// reference; they differ in what a fragment's coverage is and how a pixel's list is combined.
#define FF_HAIR_BLEND 0u     // the seed: exact coverage, sorted by depth, blended back to front
#define FF_HAIR_UNSORTED 1u  // exact coverage, blended in submission order (no sorting)
#define FF_HAIR_ZBUFFER 2u   // opaque one-pixel lines, nearest wins (no coverage, no blending)
#define FF_HAIR_WBOIT 3u     // exact coverage, weighted blended OIT (McGuire & Bavoil 2013)

// Hair shadows: none (meshes only), the seed's binary composite buffer, or deep opacity maps.
#define FF_HAIR_SHADOWS_NONE 0u
#define FF_HAIR_SHADOWS_BINARY 1u
#define FF_HAIR_SHADOWS_DOM 2u
// Level of detail: polyline simplification merges segments only up to this length in the view's
// pixels (texels), so that merged segments stay cheap to draw.
#define FF_LOD_MAX_SEGMENT_PX 8.0
#define FF_DOM_MAX_LAYERS 16
#define FF_DOM_SCALE 4096.0  // fixed-point scale of stored optical depth
// A strand point whose deep-opacity transmittance is below this is taken as unlit by that light
// (and the meshes' shadow lookup skipped): a thousandth of its light.
#define FF_DOM_DARK (1.0 / 1024.0)
// Deep opacity maps: per light and texel one record of (layers + 1) uints: the nearest hair depth,
// then the layers (optical depth in fixed point). While the maps are drawn the depth is kept as the
// complement of its float bits (so that the cleared record, all zeros, is "no hair" and atomicMax
// finds the nearest) and the layers per layer; the composite pass turns the depth into float bits
// (FF_SHADOW_EMPTY where no hair) and the layers into running sums. One record per texel keeps a
// walk's and a lookup's reads in one or two cache lines.
#define FF_DOM_RECORD(layers) ((layers) + 1u)
// What the hair pass of the shadow buffers writes.
#define FF_HAIR_MAP_DEPTH 0u        // the binary composite's hair depth map
#define FF_HAIR_MAP_DOM_NEAREST 1u  // the deep-opacity records' nearest depths
#define FF_HAIR_MAP_OPACITY 2u      // the deep-opacity layers

// Surface paths.
#define FF_SURFACES_BVH 0u
#define FF_SURFACES_RAYQUERY 1u

// Workgroup sizes.
#define FF_TILE_X 8
#define FF_TILE_Y 8
#define FF_LINEAR_GROUP 64

// Shadow-buffer depths are stored as floats in [0, 1] (normalized light-space depth, see GpuLight);
// "nothing here" is 1.0. Non-negative floats order like their bit patterns, so the hair pass can
// atomicMin them as uints.
#define FF_SHADOW_EMPTY 1.0

// A light and its shadow buffer. Light space: origin, orthonormal axes (axis_x, axis_y, direction).
// A world point p has light coordinates x = dot(p - origin, axis_x), y = ..., z = dot(p - origin, dir).
//  directional: u = x * scale.x, v = y * scale.y                    (orthographic, fitted to the scene)
//  spot:        u = x * scale.x / z, v = y * scale.y / z             (scale = 1 / tan(cone))
// Shadow texel (column, row) = ((u, v) * 0.5 + 0.5) * res; normalized depth d = (z - near) / (far - near).
FF_STRUCT(GpuLight) {
    vec4 origin;     // xyz; w = type (FF_LIGHT_*)
    vec4 direction;  // xyz unit: the direction the light travels; w = cos(cone half angle) (spot)
    vec4 axis_x;     // xyz unit; w = scale.x
    vec4 axis_y;     // xyz unit; w = scale.y
    vec4 radiance;   // rgb = color * intensity; w unused
    vec4 depth;      // x = near, y = far, z = world size of one shadow texel at z = 1 (spot) or anywhere (dir.),
                     // w = first deep-opacity layer's thickness in normalized depth
    uvec4 shadow;    // x = offset of this light's map in the hairless and composite buffers (texels),
                     // y = their resolution, z = deep-opacity layer growth ratio (float bits,
                     // shadow.glsl), w = the hair maps' resolution (light i's at i * w * w texels)
    vec4 hair_map;   // the hair maps' window of the light's view: hair-map (u, v) = ((u, v) - xy) * z,
                     // z >= 1; w = a hair texel's size over a hairless-map texel's (shadow.y / shadow.w / z).
                     // Deep opacity maps zoom onto the hair's bounds; the binary composite shares
                     // the hairless map's projection (xy = 0, z = w = 1).
};

FF_STRUCT(GpuCamera) {
    vec4 eye;       // xyz; w = tan(fov_y / 2)
    vec4 forward;   // xyz unit; w = aspect (width / height)
    vec4 right;     // xyz unit
    vec4 up;        // xyz unit
    uvec4 size;     // x = width, y = height
};

// Per-frame constants (uniform buffer, binding FF_BIND_FRAME in every pass).
FF_STRUCT(GpuFrame) {
    GpuCamera camera;
    vec4 ambient;     // rgb: ambient light for meshes (times albedo)
    vec4 background;  // rgba, straight: the image is composited over it
    uvec4 counts;     // x = light count, y = surface path, z = pcf kernel size (odd, texels), w = surface spp (per axis)
    vec4 bias;        // x = mesh normal offset (texels), y = mesh depth bias (texels), z = hair bias (texels),
                      // w = hair bias in the deep opacity maps (their texels)
    uvec4 shadow_mode; // x = hair shadows (FF_HAIR_SHADOWS_*), y = deep-opacity layers, z = deep-opacity
                       // filter kernel (texels per side), w unused
    GpuLight lights[FF_MAX_LIGHTS];
};

// CPU-built BVH, flattened (binned SAH; engine/accel/bvh.h). Node 0 is the root. Interior nodes have
// count == 0 and children left_or_first and left_or_first + 1; leaves have count > 0 triangles
// whose global ids are bvh_prims[left_or_first .. left_or_first + count).
FF_STRUCT(GpuBvhNode) {
    vec4 lo;   // xyz = box min; w = uintBitsToFloat(left_or_first)
    vec4 hi;   // xyz = box max; w = uintBitsToFloat(count)
};

// Hair: points (xyz, w = diameter), per-point colour (rgb = Kd, a = opacity = 1 - transparency), and
// one record per segment: x = index of its first point (the segment joins points x and x + 1),
// y = strand index | FF_SEG_ROOT | FF_SEG_TIP. Per strand: the material index.
#define FF_SEG_ROOT 0x40000000u
#define FF_SEG_TIP 0x80000000u
#define FF_SEG_STRAND_MASK 0x3fffffffu

// A segment as drawn from one view (camera or light): its two points and their neighbours along the
// (possibly simplified) strand, for mitred joints. Built once for full detail, or per view by the
// level-of-detail pass (shaders/lod.comp), which drops, widens and simplifies strands.
// 16 bytes: x = point a; y = strand index | FF_SEG_ROOT | FF_SEG_TIP; z = (b - a) | (a - previous) << 8 |
// (next - b) << 16 (previous = a at a root, next = b at a tip; simplification skips at most 16 points);
// w = floatBitsToUint(width scale).
FF_STRUCT(GpuDrawSegment) {
    uvec4 v;
};
// A draw list has the full list's layout: strand k owns the same slots, its kept segments first and
// then empty slots (all zero: width scale 0) that consumers skip. So no pass needs the list's
// length, and the level-of-detail pass needs no allocation.

// Level-of-detail counters, per view (FF_LOD_COUNT uints each).
#define FF_LOD_SEGMENTS 0      // draw segments written
#define FF_LOD_STRANDS 1       // strands drawn
#define FF_LOD_CULLED 2        // strands outside the view
#define FF_LOD_THINNED 3       // strands dropped by stochastic simplification
#define FF_LOD_SIMPLIFIED 4    // segments removed by polyline simplification
#define FF_LOD_COUNT 8

FF_STRUCT(GpuHairMaterial) {
    vec4 ambient;   // rgb = Ka
    vec4 specular;  // rgb = Ks, w = shininess n
    vec4 params;    // x = shift psi (radians)
};

// One stored hair fragment (per-pixel linked list node): 16 bytes.
FF_STRUCT(GpuFragment) {
    float depth;  // distance along the primary ray
    uint rg;      // packHalf2x16(I.r, I.g)
    uint ba;      // packHalf2x16(I.b, A): A = coverage x opacity
    uint next;    // index of the next node, FF_NIL at the end
};
#define FF_NIL 0xffffffffu

// Counters written by the strand visibility passes (one uint array, read back for --stats).
#define FF_STAT_FRAGMENTS 0      // fragments produced (stored or not; tiles: evaluated in front of the surface)
#define FF_STAT_POOL_OVERFLOW 1  // fragments that did not fit the node pool
#define FF_STAT_PIXEL_OVERFLOW 2 // pixels with more fragments than the per-pixel limit (tail merged)
#define FF_STAT_MAX_LIST 3       // longest per-pixel list
#define FF_STAT_DEPTH_CULLED 4   // fragments behind the hairless surface
#define FF_STAT_TILE_ENTRIES 5   // tiles: (segment, tile) entries binned
#define FF_STAT_TILES 6          // tiles: tiles with at least one entry
#define FF_STAT_BATCHES 7        // tiles: batches resolved
#define FF_STAT_PIXELS_DONE 8    // tiles: pixels that stopped early (mask full / transmittance below FF_TILE_DONE_T)
#define FF_STAT_TILES_DONE 9     // tiles: tiles that stopped before their last entry (every pixel done)
#define FF_STAT_HIDDEN 10        // tiles, mask visibility: fragments whose samples were all covered already
#define FF_STAT_ENTRY_OVERFLOW 11 // tiles: entries dropped because one tile row exceeded the entry buffer
#define FF_STAT_TILES_REDONE 12  // tiles: tiles that needed more than their sorted prefix (resolved twice)
#define FF_STAT_ENTRIES_OCCLUDED 13 // tiles: (segment, tile) pairs not binned, the segment wholly behind the tile's hairless surface
#define FF_STAT_COUNT 16

// Tiled strand visibility (strand_bin.comp, strand_scan.comp, strand_tile.comp; README "Strand
// visibility"). The screen is cut into FF_STRAND_TILE-pixel square tiles; each segment is binned into
// the tiles its footprint reaches, with a depth key; each tile is one workgroup that sorts its entries
// in place and resolves them front to back, FF_TILE_BATCH at a time.
#define FF_STRAND_TILE 8
#define FF_TILE_BATCH 64       // = FF_STRAND_TILE^2: one entry per invocation
#define FF_TILE_FRAGMENTS 1024  // fragments one batch stores in workgroup memory
#define FF_SCAN_GROUP 256
// Visibility inside a pixel (RenderSettings::visibility): sub-pixel coverage masks (the A-buffer) or the
// seed's independent coverage (Eq. 13.5, front to back).
#define FF_VIS_MASK 0u
#define FF_VIS_INDEPENDENT 1u
// Independent visibility stops a pixel once its transmittance is below this (what is behind changes
// the pixel by less than this times its intensity).
#define FF_TILE_DONE_T (1.0 / 1024.0)
// strand_bin.comp's two walks.
#define FF_BIN_COUNT 0u
#define FF_BIN_WRITE 1u
// The count walk leaves each draw-list slot's tiles for the write walk in one word: FF_TILE_SET_NONE (no tiles),
// FF_TILE_SET_WALK (more than 3 x 3 tiles: the write walk builds the footprint again), or FF_TILE_SET_BIT | the
// first tile (x in bits 9-19, y in bits 20-30) | a 3 x 3 mask of the tiles from there (bit 3 dy + dx).
#define FF_TILE_SET_NONE 0u
#define FF_TILE_SET_WALK 1u
#define FF_TILE_SET_BIT 0x80000000u
// strand_sort.comp and strand_tile.comp run twice per band (GpuTilePush.mode). First every tile: the sort puts
// only the front `prefix` entries in order (the rest stays a heap), and a tile that uses them all before it is
// done stops without writing and is listed in the redo buffer. Then the listed tiles only: the sort finishes
// their order, the tile pass resolves them again from the front. Early termination means most tiles never
// read past their front entries, so most of the full sort is saved; the image is the full sort's.
#define FF_TILES_FIRST 0u
#define FF_TILES_REDO 1u
// The redo buffer: indirect dispatch arguments (x, y, 1) for one workgroup per listed tile, the listed count,
// then the listed tiles. A dispatch holds at most FF_REDO_ROW groups per dimension, so list entry i is group
// (i % FF_REDO_ROW, i / FF_REDO_ROW); x and y grow by atomicMax as tiles are listed.
#define FF_REDO_COUNT 3u
#define FF_REDO_LIST 4u
#define FF_REDO_ROW 65535u
#ifndef __cplusplus
// The entries of an n-entry tile that its first sort puts in order: all of a tile of up to 2 x prefix (sorting
// them costs little more than the front, and such tiles often never fill: a redo would resolve them twice),
// the front `prefix` of a larger one (prefix 0: all).
uint tile_prefix(uint n, uint prefix) { return prefix == 0u || n <= 2u * prefix ? n : prefix; }
#endif

// Push constants of the tiled passes (tile_depth, strand_bin, strand_scan, strand_sort, strand_tile).
FF_STRUCT(GpuTilePush) {
    uint segment_count;  // draw-list slots
    uint tiles_x;
    uint tiles_y;
    uint row0;           // this band's tile rows: [row0, row1)
    uint row1;
    uint base;           // entry index of the band's first entry (its entries are stored from 0)
    uint capacity;       // entries the entry buffer holds
    uint method;         // FF_HAIR_*
    uint visibility;     // FF_VIS_*
    uint max_per_pixel;  // independent visibility: fragments blended exactly, the rest merged behind them
    uint mode;           // strand_bin.comp: FF_BIN_*; strand_sort.comp, strand_tile.comp: FF_TILES_*
    uint prefix;         // strand_sort.comp, strand_tile.comp: entries sorted in the first run (0: all)
};

// ---- Shader interfaces ----------------------------------------------------------------------------
// Each shader's descriptor bindings (set 0) and push-constant block. GLSL declares its buffers at these
// binding numbers and its push constants as these structs; C++ binds by the same names (vk::at) and
// describes each pipeline's layout from the counts (render/shader_interfaces.h). At build time
// ff_check_shaders compares every compiled shader's SPIR-V with its C++ description (binding count and
// types, push-constant size): a mismatch fails the build.
#define FF_B_FRAME 0  // the frame constants (frame.glsl), a uniform buffer, in every shader that includes it

// surface_bvh.comp, surface_rq.comp (surface.glsl); the BVH variant has no TLAS binding
#define FF_B_SURFACE_TRI_POS 1
#define FF_B_SURFACE_TRI_NRM 2
#define FF_B_SURFACE_MATERIALS 3
#define FF_B_SURFACE_NODES 4
#define FF_B_SURFACE_PRIMS 5
#define FF_B_SURFACE_SHADOW 6
#define FF_B_SURFACE_OUT_COLOR 7
#define FF_B_SURFACE_OUT_DEPTH 8
#define FF_B_SURFACE_OPACITY 9
#define FF_B_SURFACE_EDGES 10
#define FF_B_SURFACE_TLAS 11
#define FF_BINDINGS_SURFACE_BVH 11
#define FF_BINDINGS_SURFACE_RQ 12
// The surface pass samples every pixel (FF_SURFACE_EVERY_PIXEL) or the pixels surface_edges.comp listed
// (FF_SURFACE_LISTED), spp x spp times each.
#define FF_SURFACE_EVERY_PIXEL 0u
#define FF_SURFACE_LISTED 1u
FF_PUSH(GpuSurfacePush) {
    uint mode;  // FF_SURFACE_*
    uint spp;   // samples per pixel per axis
};
// surface_edges.comp: the pixels whose one-sample neighbourhood shows an edge, for the surface pass to
// supersample. The list buffer: indirect dispatch arguments (x, y, 1) for one workgroup of FF_TILE_X x FF_TILE_Y
// per that many listed pixels (x at most FF_REDO_ROW), the listed count, then the listed pixel indices.
#define FF_B_EDGES_COLOR 1
#define FF_B_EDGES_DEPTH 2
#define FF_B_EDGES_LIST 3
#define FF_BINDINGS_EDGES 4
#define FF_EDGES_COUNT 3u
#define FF_EDGES_LIST 4u
// An edge: coverage differing from a 4-neighbour's by more than FF_EDGE_CONTRAST, colour (linear, any channel) by
// more than FF_EDGE_COLOUR, or depths by more than FF_EDGE_DEPTH of the nearer. (Colour steps of 1/64 also listed
// the strand-scale hair shadows on the meshes, twice as many pixels on the dense head for the same FLIP.)
#define FF_EDGE_CONTRAST (1.0 / 64.0)
#define FF_EDGE_COLOUR (1.0 / 16.0)
#define FF_EDGE_DEPTH 0.02

// hair_shade.comp
#define FF_B_SHADE_POINTS 1
#define FF_B_SHADE_COLORS 2
#define FF_B_SHADE_SEGMENTS 3
#define FF_B_SHADE_STRAND_MAT 4
#define FF_B_SHADE_MATERIALS 5
#define FF_B_SHADE_SHADOW 6
#define FF_B_SHADE_OPACITY 7
#define FF_B_SHADE_INTENSITY 8
#define FF_B_SHADE_TIPS 9
#define FF_B_SHADE_LIT 10
#define FF_B_SHADE_TILE_SETS 11
#define FF_BINDINGS_SHADE 12
// hair_shade.comp runs twice: every drawn segment's first point, queueing the tip segments; then the queued tips'
// last points. With the tiled visibility the tiles' count walk (strand_bin.comp) runs first, and a point is shaded
// only where a segment it ends has an entry in some tile (tile_sets != FF_TILE_SET_NONE): the others lie off
// screen or behind the hairless surface, and no fragment reads them. The tip queue: its count at FF_TIPS_COUNT, the
// points whose lit fractions were looked up (not kept from an earlier frame) at FF_TIPS_RELIT, the points shaded at
// FF_TIPS_SHADED, then the queued draw-list slots.
#define FF_SHADE_FIRST_POINTS 0u
#define FF_SHADE_TIPS 1u
#define FF_TIPS_COUNT 0u
#define FF_TIPS_RELIT 1u
#define FF_TIPS_SHADED 2u
#define FF_TIPS_LIST 3u
// The lit fractions S_i kept between frames (they depend on the shadow buffers and the strand, not on the camera):
// point_count tags, then each light's S_i of every point (float bits), light after light. A point's tag is
// FF_LIT_TAG(generation, its tangent's steps back and forward along the strand, which the level of detail changes);
// its S_i are reused while the tag matches. The renderer counts shadow-buffer generations 1..FF_LIT_GENERATIONS - 1
// and clears the tags when it wraps; generation 0 keeps nothing (the cache did not fit).
#define FF_LIT_GENERATIONS 65536u
#define FF_LIT_TAG(generation, back, forward) (((generation) << 16) | ((back) << 8) | (forward))
FF_PUSH(GpuShadePush) {
    uint segment_count;  // draw-list slots
    uint mode;           // FF_SHADE_*
    uint tip_capacity;   // slots of the tip queue (at least the scene's strands: a strand has one tip)
    uint point_count;    // the scene's points: the lit buffer's stride
    uint generation;     // the shadow buffers' generation, 1..FF_LIT_GENERATIONS - 1; 0: no lit buffer
    float thin_px;       // the deep opacity walks' thinning width, texels (GpuShadowHairPush), 0: none
    uint binned_only;    // 1: shade only the points of segments with tile entries (FF_B_SHADE_TILE_SETS); 0: every one
};

// lod.comp
#define FF_B_LOD_POINTS 1
#define FF_B_LOD_STRAND_SEGS 2
#define FF_B_LOD_SEGMENTS 3
#define FF_B_LOD_DRAW 4
#define FF_B_LOD_DRAW_STRANDS 5
#define FF_B_LOD_COUNTERS 6
#define FF_BINDINGS_LOD 7
FF_PUSH(GpuLodPush) {
    uint strand_count;
    float lod_px;  // the screen-space error setting, pixels
};

// raytrace.comp
#define FF_B_RT_TRI_POS 1
#define FF_B_RT_TRI_NRM 2
#define FF_B_RT_MATERIALS 3
#define FF_B_RT_NODES 4
#define FF_B_RT_PRIMS 5
#define FF_B_RT_POINTS 6
#define FF_B_RT_COLORS 7
#define FF_B_RT_SEGMENTS 8
#define FF_B_RT_STRAND_MAT 9
#define FF_B_RT_HAIR_MATERIALS 10
#define FF_B_RT_ACCUM 11
#define FF_B_RT_DEPTH 12
#define FF_BINDINGS_RT 13
FF_PUSH(GpuRaytracePush) {
    uint triangle_count;  // prims below are triangles, the rest segments (prim - triangle_count)
    uint n;               // samples per pixel per axis
    uint row0;            // first sample row of this dispatch
    uint rows;            // sample rows in this dispatch
};

// resolve.comp
#define FF_B_RESOLVE_SURF_COLOR 1
#define FF_B_RESOLVE_SURF_DEPTH 2
#define FF_B_RESOLVE_HEADS 3
#define FF_B_RESOLVE_NODES 4
#define FF_B_RESOLVE_OUT_COLOR 5
#define FF_B_RESOLVE_OUT_DEPTH 6
#define FF_B_RESOLVE_STATS 7
#define FF_BINDINGS_RESOLVE 8
FF_PUSH(GpuResolvePush) {
    uint band_y0;
    uint band_y1;
    uint capacity;      // node pool size: a list longer than that is corrupt, stop walking it
    uint stats_offset;  // this band's FF_STAT_COUNT counters
    uint method;        // FF_HAIR_*
};

// shadow_mesh.vert (+ shadow_mesh.frag, which binds nothing)
#define FF_B_SHADOW_MESH_TRI_POS 1
#define FF_BINDINGS_SHADOW_MESH 2
FF_PUSH(GpuShadowMeshPush) {
    uint light;
};

// shadow_hair.comp
#define FF_B_SHADOW_HAIR_POINTS 1
#define FF_B_SHADOW_HAIR_SEGMENTS 2
#define FF_B_SHADOW_HAIR_HAIR 3
#define FF_B_SHADOW_HAIR_COLORS 4
#define FF_B_SHADOW_HAIR_OPACITY 5
#define FF_B_SHADOW_HAIR_STRAND_SEGMENTS 6
#define FF_BINDINGS_SHADOW_HAIR 7
FF_PUSH(GpuShadowHairPush) {
    uint light;
    uint strand_count;
    uint mode;      // FF_HAIR_SHADOWS_*
    uint res;       // the hair maps' resolution (GpuLight.shadow.w)
    float thin_px;  // > 0: stochastic thinning below this width, texels (deep opacity with level of detail)
};

// shadow_composite.comp (no frame constants)
#define FF_B_COMPOSITE_MESH 0
#define FF_B_COMPOSITE_HAIR 1
#define FF_B_COMPOSITE_COMPOSITE 2
#define FF_B_COMPOSITE_OPACITY 3
#define FF_BINDINGS_COMPOSITE 4
FF_PUSH(GpuCompositePush) {
    uint count;   // texels of all lights
    uint mode;    // FF_HAIR_SHADOWS_BINARY or FF_HAIR_SHADOWS_DOM
    uint layers;  // deep-opacity layers per light
};

// strand.comp (lists visibility)
#define FF_B_STRAND_POINTS 1
#define FF_B_STRAND_COLORS 2
#define FF_B_STRAND_SEGMENTS 3
#define FF_B_STRAND_INTENSITY 4
#define FF_B_STRAND_SURF_DEPTH 5
#define FF_B_STRAND_HEADS 6
#define FF_B_STRAND_NODES 7
#define FF_B_STRAND_STATS 8
#define FF_BINDINGS_STRAND 9
FF_PUSH(GpuStrandPush) {
    uint segment_count;
    uint band_y0;
    uint band_y1;
    uint capacity;
    uint stats_offset;  // this band's FF_STAT_COUNT counters
    uint method;        // FF_HAIR_*
};

// The tiled passes; all five take GpuTilePush.
// strand_bin.comp
#define FF_B_BINNING_POINTS 1
#define FF_B_BINNING_SEGMENTS 2
#define FF_B_BINNING_CURSOR 3
#define FF_B_BINNING_ENTRIES 4
#define FF_B_BINNING_STATS 5
#define FF_B_BINNING_TILE_SETS 6
#define FF_B_BINNING_TILE_FAR 7
#define FF_BINDINGS_BINNING 8
// tile_depth.comp
#define FF_B_TILE_DEPTH_SURF_DEPTH 1
#define FF_B_TILE_DEPTH_FAR 2
#define FF_BINDINGS_TILE_DEPTH 3
// strand_scan.comp (no frame constants)
#define FF_B_SCAN_COUNTS 0
#define FF_B_SCAN_OFFSETS 1
#define FF_B_SCAN_CURSOR 2
#define FF_B_SCAN_ROW_ENDS 3
#define FF_B_SCAN_STATS 4
#define FF_BINDINGS_SCAN 5
// strand_sort.comp (no frame constants)
#define FF_B_SORT_COUNTS 0
#define FF_B_SORT_OFFSETS 1
#define FF_B_SORT_ENTRIES 2
#define FF_B_SORT_REDO 3
#define FF_BINDINGS_SORT 4
// strand_tile.comp
#define FF_B_TILE_POINTS 1
#define FF_B_TILE_SEGMENTS 2
#define FF_B_TILE_INTENSITY 3
#define FF_B_TILE_SURF_COLOR 4
#define FF_B_TILE_SURF_DEPTH 5
#define FF_B_TILE_COUNTS 6
#define FF_B_TILE_OFFSETS 7
#define FF_B_TILE_ENTRIES 8
#define FF_B_TILE_OUT_COLOR 9
#define FF_B_TILE_OUT_DEPTH 10
#define FF_B_TILE_STATS 11
#define FF_B_TILE_REDO 12
#define FF_BINDINGS_TILE 13

// Triangles, global ids: 3 consecutive vec4 positions (w of the first = mesh index) and 3 normals.
// Per mesh: albedo.
FF_STRUCT(GpuMeshMaterial) {
    vec4 albedo;  // rgb
};

#ifdef __cplusplus
static_assert(sizeof(GpuLight) == 128);
static_assert(sizeof(GpuCamera) == 80);
static_assert(sizeof(GpuFrame) == 80 + 16 * 5 + 128 * FF_MAX_LIGHTS);
static_assert(sizeof(GpuBvhNode) == 32);
static_assert(sizeof(GpuHairMaterial) == 48);
static_assert(sizeof(GpuFragment) == 16);
static_assert(sizeof(GpuDrawSegment) == 16);
static_assert(sizeof(GpuTilePush) == 48);
// The push-constant structs are packed 4-byte fields, so their size is the GLSL block's (checked against the
// SPIR-V by ff_check_shaders).
static_assert(sizeof(GpuShadePush) == 28 && sizeof(GpuSurfacePush) == 8 && sizeof(GpuShadowMeshPush) == 4 && sizeof(GpuLodPush) == 8);
static_assert(sizeof(GpuCompositePush) == 12 && sizeof(GpuRaytracePush) == 16 && sizeof(GpuResolvePush) == 20);
static_assert(sizeof(GpuShadowHairPush) == 20 && sizeof(GpuStrandPush) == 24);
static_assert(offsetof(GpuShadowHairPush, thin_px) == 16 && offsetof(GpuLodPush, lod_px) == 4);
static_assert(offsetof(GpuTilePush, mode) == 40 && offsetof(GpuStrandPush, method) == 20);
}  // namespace ff::gpu
#endif

#endif
