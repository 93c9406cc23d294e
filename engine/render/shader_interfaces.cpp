#include "render/shader_interfaces.h"

#include <algorithm>

#include "ff_shared.h"

namespace ff::shaders {

namespace {

// `count` bindings: the frame constants (a uniform buffer) at FF_B_FRAME when `frame`, storage buffers
// elsewhere, and an acceleration structure at `tlas` (when given).
std::vector<VkDescriptorType> layout(uint32_t count, bool frame, int tlas = -1) {
    std::vector<VkDescriptorType> t(count, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    if (frame) t[FF_B_FRAME] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    if (tlas >= 0) t[size_t(tlas)] = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
    return t;
}

}  // namespace

const vk::ShaderInterface surface_bvh{"surface_bvh.comp", layout(FF_BINDINGS_SURFACE_BVH, true),
                                     sizeof(gpu::GpuSurfacePush)};
const vk::ShaderInterface surface_rq{"surface_rq.comp", layout(FF_BINDINGS_SURFACE_RQ, true, FF_B_SURFACE_TLAS),
                                    sizeof(gpu::GpuSurfacePush)};
const vk::ShaderInterface surface_edges{"surface_edges.comp", layout(FF_BINDINGS_EDGES, true), 0};
const vk::ShaderInterface hair_shade{"hair_shade.comp", layout(FF_BINDINGS_SHADE, true), sizeof(gpu::GpuShadePush)};
const vk::ShaderInterface lod{"lod.comp", layout(FF_BINDINGS_LOD, true), sizeof(gpu::GpuLodPush)};
const vk::ShaderInterface raytrace{"raytrace.comp", layout(FF_BINDINGS_RT, true), sizeof(gpu::GpuRaytracePush)};
const vk::ShaderInterface resolve{"resolve.comp", layout(FF_BINDINGS_RESOLVE, true), sizeof(gpu::GpuResolvePush)};
const vk::ShaderInterface shadow_mesh{"shadow_mesh.vert", layout(FF_BINDINGS_SHADOW_MESH, true),
                                      sizeof(gpu::GpuShadowMeshPush)};
const char* const shadow_mesh_frag = "shadow_mesh.frag";
const vk::ShaderInterface shadow_hair{"shadow_hair.comp", layout(FF_BINDINGS_SHADOW_HAIR, true),
                                      sizeof(gpu::GpuShadowHairPush)};
const vk::ShaderInterface shadow_composite{"shadow_composite.comp", layout(FF_BINDINGS_COMPOSITE, false),
                                           sizeof(gpu::GpuCompositePush)};
const vk::ShaderInterface strand{"strand.comp", layout(FF_BINDINGS_STRAND, true), sizeof(gpu::GpuStrandPush)};
const vk::ShaderInterface strand_bin{"strand_bin.comp", layout(FF_BINDINGS_BINNING, true), sizeof(gpu::GpuTilePush)};
const vk::ShaderInterface tile_depth{"tile_depth.comp", layout(FF_BINDINGS_TILE_DEPTH, true), sizeof(gpu::GpuTilePush)};
const vk::ShaderInterface strand_scan{"strand_scan.comp", layout(FF_BINDINGS_SCAN, false), sizeof(gpu::GpuTilePush)};
const vk::ShaderInterface strand_sort{"strand_sort.comp", layout(FF_BINDINGS_SORT, false), sizeof(gpu::GpuTilePush)};
const vk::ShaderInterface strand_tile{"strand_tile.comp", layout(FF_BINDINGS_TILE, true), sizeof(gpu::GpuTilePush)};

const std::vector<const vk::ShaderInterface*>& all() {
    static const std::vector<const vk::ShaderInterface*> list = {
        &surface_bvh, &surface_rq, &surface_edges, &hair_shade, &lod, &raytrace, &resolve, &shadow_mesh, &shadow_hair,
        &shadow_composite, &strand, &strand_bin, &tile_depth, &strand_scan, &strand_sort, &strand_tile};
    return list;
}

uint32_t linear_groups(uint32_t n) {
    return std::clamp<uint32_t>((n + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 1u, 65535u);
}

}  // namespace ff::shaders
