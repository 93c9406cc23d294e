// What a frame can vary, and what it reports.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ff {

enum class SurfacePath { automatic, rayquery, bvh };

// How hair shadows itself and the meshes (when hair_shadows is on): the seed's composite buffer
// with a binary depth test (hair is an opaque occluder), or deep opacity maps (fractional: a hair
// casts shadow in proportion to its coverage of the shadow texel and its opacity).
enum class HairShadowMode { binary, dom };

// How the hair is drawn. blend: the seed method (exact coverage, sorted back to front; with a small
// max_per_pixel it is a k-buffer). unsorted: the same fragments blended in submission order.
// zbuffer: aliased opaque one-pixel lines (Csuri 1979, Watanabe & Suenaga 1989). wboit: weighted
// blended order-independent transparency (McGuire & Bavoil 2013). raytrace: the brute-force
// reference (everything ray traced, strands as cylinders, supersampled, exact shadows).
enum class Method { blend, unsorted, zbuffer, wboit, raytrace };

// How the strands' fragments are resolved (README "Strand visibility"). mask: screen tiles resolved
// front to back with sub-pixel coverage masks (the A-buffer: a strand hides exactly the part of the
// pixel it covers). independent: the same tiles, each fragment's coverage independent of the others
// (the seed's Eq. 13.5). lists: the seed pipeline as first built, per-pixel linked lists sorted and
// blended back to front (Eq. 13.5; the baseline).
enum class Visibility { mask, independent, lists };
// Which pixels the surface pass samples surface_spp x surface_spp times: those at an edge of the one-sample
// image, or all.
enum class SurfaceAa { edges, all };

struct RenderSettings {
    Method method = Method::blend;
    uint32_t raytrace_spp = 16;      // reference: samples per pixel, a square (1, 4, 16, ..., 1024)
    SurfacePath surfaces = SurfacePath::automatic;  // automatic: ray queries on a GPU that has them, else the BVH
    uint32_t shadow_res = 2048;      // texels per side of every shadow buffer
    uint32_t pcf = 3;                // percentage-closer filter kernel, texels per side
    uint32_t surface_spp = 3;        // surface samples per pixel, per axis (stratified), where surface_aa says
    SurfaceAa surface_aa = SurfaceAa::edges;
    Visibility visibility = Visibility::mask;  // the most accurate; lists: the baseline (README "Strand visibility")
    uint32_t max_per_pixel = 32;     // lists: fragments sorted exactly per pixel (1..128), farther ones merged;
                                     // independent: fragments blended exactly (front to back), the rest merged;
                                     // mask: no limit (a pixel stops when its samples are covered)
    uint64_t fragment_budget = 256ull << 20;  // bytes for the tile entries / fragment node pool (capped by the device)
    // Tiles: the entries each tile's first sort puts in order (README "Strand visibility"); a tile that needs
    // more is sorted in full and resolved again. 0 sorts every entry at once. Speed only: the image is the same.
    uint32_t tile_sort_prefix = 512;
    // Shadow biases, in shadow texels (README "Shadows"): meshes move the lookup point along the
    // normal and subtract a depth bias; strands subtract a depth bias only.
    float mesh_normal_offset = 1.5f;
    float mesh_depth_bias = 1.0f;
    float hair_depth_bias = 3.0f;
    float dom_depth_bias = 0.25f;    // the same for strands in the deep opacity maps, their texels (chosen on the bench, which
                                     // also leave out the point's own strand: README "Hair shadows")
    bool hair_shadows = true;        // hair casts shadows (on meshes and on hair)
    HairShadowMode hair_shadow_mode = HairShadowMode::dom;  // binary: the seed method (README "Hair shadows")
    uint32_t dom_layers = 6;         // deep opacity map layers (1..FF_DOM_MAX_LAYERS; chosen on the bench)
    uint32_t dom_res = 1024;         // deep opacity maps' resolution (their window zooms onto the hair)
    bool dom_res_auto = true;        // dom_res is the default: halved where the lights' maps would not fit the
                                     // device (fit_to_device); --dom-res sets it exactly
    uint32_t dom_pcf = 1;            // deep-opacity filter kernel, texels per side (1 = bilinear)
    float dom_growth = 0.0f;         // layer growth ratio; 0 = span the hair's depth
    float dom_spacing = 0.0f;        // first layer's thickness, world units; 0 = one deep-opacity texel
    bool hair = true;                // draw the strands at all
    // Shadow buffers do not depend on the camera: by default they are made on a renderer's first frame
    // and kept. Off: remade every frame, as moving hair or lights need (and as the bench times them).
    bool cache_shadows = true;
    // Level of detail (README "Level of detail"): per view, strands outside it are culled, strands
    // projected thinner than lod_px are stochastically thinned and widened, and polylines are
    // simplified to within lod_px / 2. One setting, in pixels (texels for shadow buffers).
    bool lod = true;
    float lod_px = 0.1f;
    bool spatial_order = true;       // submit strands in Morton order (speed only; tests turn it off)
};

struct FrameStats {
    std::string device;
    std::string surface_path;            // "rayquery" or "bvh"
    // Milliseconds per pass: GPU timestamps on a GPU; on a CPU device (lavapipe) each pass is its own
    // submission timed on the host, because its timestamps do not bracket a pass's work.
    std::vector<std::pair<std::string, double>> passes;
    double gpu_ms = 0.0;                 // sum of the passes (the frame's device time)
    double wall_ms = 0.0;                // CPU wall time of the frame (submit to readback)
    // The run's start-up, milliseconds (filiform-render fills it): scene_file (parse), device (Vulkan context),
    // geometry (generators, files), upload_and_pipelines (GPU scene, BVH/TLAS, pipelines), first_frame (its wall
    // time: shaders are compiled on first use on lavapipe), to_first_image (process start to the first frame read).
    std::vector<std::pair<std::string, double>> startup;
    uint32_t width = 0, height = 0;
    uint64_t triangles = 0, strands = 0, segments = 0;
    uint64_t fragments = 0;              // hair fragments stored
    uint64_t depth_culled = 0;           // hair fragments behind the hairless surfaces
    uint64_t pool_overflow = 0;          // fragments dropped because a one-row band overflowed the pool
    uint64_t pixel_overflow = 0;         // pixels whose list exceeded max_per_pixel (tail merged)
    uint64_t max_list = 0;               // longest per-pixel list
    uint32_t bands = 1;                  // screen bands the strand pass was split into
    uint64_t pool_bytes = 0;             // size of the fragment node pool
    uint32_t retries = 0;                // strand passes re-run with more bands after an overflow
    // Tiled visibility (README "Strand visibility").
    std::string visibility;              // "mask", "independent" or "lists"
    uint64_t tiles = 0;                  // tiles with at least one entry
    uint64_t tile_entries = 0;           // (segment, tile) entries binned
    uint64_t tile_batches = 0;           // batches of entries resolved (FF_TILE_BATCH or fewer each)
    uint64_t pixels_done = 0;            // pixels that stopped early (mask full / transmittance negligible)
    uint64_t tiles_done = 0;             // tiles that stopped before their last entry
    uint64_t hidden = 0;                 // mask: fragments whose samples were all covered already
    uint64_t entry_overflow = 0;         // entries dropped: one tile row exceeded the entry buffer
    uint64_t tiles_redone = 0;           // tiles that needed more than their sorted front entries (resolved twice)
    uint64_t surface_refined = 0;        // pixels the surface pass supersampled (--surface-spp, --surface-aa)
    uint64_t points_relit = 0;           // strand points whose lit fractions S_i were looked up (the others were kept)
    uint64_t points_shaded = 0;          // strand points shaded (tiles: those of segments with tile entries)
    uint64_t entries_occluded = 0;       // (segment, tile) pairs not binned: wholly behind the tile's hairless surface
    uint64_t visibility_bytes = 0;       // device memory of the strand visibility (entries or lists, counters)
    uint64_t device_bytes = 0;           // device memory held by the context at the frame's end (all buffers, images)
    uint32_t device_allocations = 0;     // and in how many allocations
    // Level of detail, camera view and all light views summed (drawn / culled / thinned strands,
    // drawn / simplified-away segments).
    uint64_t lod_strands = 0, lod_culled = 0, lod_thinned = 0, lod_segments = 0, lod_simplified = 0;
};

// The hair maps' resolution: deep opacity maps have their own; the binary composite shares the
// hairless map's.
inline uint32_t hair_map_res(const RenderSettings& s) {
    return s.hair_shadow_mode == HairShadowMode::dom ? s.dom_res : s.shadow_res;
}

}  // namespace ff
