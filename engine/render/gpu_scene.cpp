#include "render/gpu_scene.h"

#include <algorithm>
#include <bit>
#include <chrono>

#include "accel/bvh.h"
#include "ff_shared.h"

namespace ff {

AccelStructure& AccelStructure::operator=(AccelStructure&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(handle, o.handle);
        std::swap(address, o.address);
        std::swap(ctx, o.ctx);
        storage = std::move(o.storage);
    }
    return *this;
}

void AccelStructure::reset() {
    if (ctx && handle) ctx->destroy_as(ctx->device, handle, nullptr);
    handle = VK_NULL_HANDLE;
    address = 0;
    storage.reset();
    ctx = nullptr;
}

static double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Builds one acceleration structure and waits for it (scene upload is not on the frame path).
static Result<AccelStructure> build_as(vk::Context& ctx, VkAccelerationStructureTypeKHR type,
                                       const VkAccelerationStructureGeometryKHR& geometry, uint32_t primitive_count) {
    VkAccelerationStructureBuildGeometryInfoKHR info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
    info.type = type;
    info.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    info.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    info.geometryCount = 1;
    info.pGeometries = &geometry;
    VkAccelerationStructureBuildSizesInfoKHR sizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
    ctx.get_as_build_sizes(ctx.device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &info, &primitive_count, &sizes);

    AccelStructure as;
    as.ctx = &ctx;
    FF_TRY(storage, vk::Buffer::create(ctx, std::max<VkDeviceSize>(sizes.accelerationStructureSize, 256),
                                       VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR, vk::Memory::gpu,
                                       "acceleration structure"));
    as.storage = std::move(storage);
    VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
    ci.buffer = as.storage.handle;
    ci.size = sizes.accelerationStructureSize;
    ci.type = type;
    FF_VK(ctx.create_as(ctx.device, &ci, nullptr, &as.handle));

    // Scratch must be aligned to minAccelerationStructureScratchOffsetAlignment: over-allocate and align.
    VkPhysicalDeviceAccelerationStructurePropertiesKHR asp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &asp;
    vkGetPhysicalDeviceProperties2(ctx.physical, &p2);
    VkDeviceSize align = std::max<VkDeviceSize>(asp.minAccelerationStructureScratchOffsetAlignment, 1);
    FF_TRY(scratch, vk::Buffer::create(ctx, std::max<VkDeviceSize>(sizes.buildScratchSize, 1) + align, 0,
                                       vk::Memory::gpu, "acceleration structure scratch"));
    info.dstAccelerationStructure = as.handle;
    info.scratchData.deviceAddress = (scratch.address + align - 1) / align * align;
    VkAccelerationStructureBuildRangeInfoKHR range{primitive_count, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
    ctx.run([&](VkCommandBuffer cmd) { ctx.cmd_build_as(cmd, 1, &info, &ranges); });
    VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    ai.accelerationStructure = as.handle;
    as.address = ctx.get_as_address(ctx.device, &ai);
    return as;
}

// The hair must fit the device before anything is built: its points (and as many draw segments) go in one
// storage buffer each. The error names the scene file and its largest hair entry, which is what to thin.
static Result<void> check_hair_budget(const vk::Context& ctx, const SceneGeometry& geo) {
    const StrandSet& st = geo.strands;
    if (st.strand_count() > FF_SEG_STRAND_MASK)
        return fail(geo.source + ": hair: " + std::to_string(st.strand_count()) + " strands, more than the limit of " +
                    std::to_string(FF_SEG_STRAND_MASK));
    const uint64_t points = st.point_count(), limit = ctx.properties.limits.maxStorageBufferRange;
    if (points * sizeof(glm::vec4) <= limit) return {};
    std::vector<uint64_t> per_entry(geo.hair_names.size(), 0);
    for (size_t k = 0; k < st.strand_count() && k < geo.strand_material.size(); ++k)
        if (geo.strand_material[k] < per_entry.size()) per_entry[geo.strand_material[k]] += st.first[k + 1] - st.first[k];
    std::string largest;
    if (!per_entry.empty()) {
        size_t e = size_t(std::ranges::max_element(per_entry) - per_entry.begin());
        largest = "; the largest entry, " + geo.hair_names[e] + ", has " + std::to_string(per_entry[e]);
    }
    return fail(geo.source + ": hair: " + std::to_string(points) + " points need " +
                std::to_string(points * sizeof(glm::vec4) >> 20) + " MiB, more than the device's storage-buffer limit of " +
                std::to_string(limit >> 20) + " MiB (at most " + std::to_string(limit / sizeof(glm::vec4)) + " points" +
                largest + ")");
}

// The strands' part of upload_scene, into `s` (whose meshes are done).
static Result<GpuScene> upload_strands(vk::Context& ctx, const SceneGeometry& geo, bool spatial_order, GpuScene s) {
    // Strands: points (xyz + diameter), colours (Kd + opacity), segments, per-strand material.
    const StrandSet& st = geo.strands;
    std::vector<glm::vec4> points(st.point_count()), colors(st.point_count());
    for (size_t i = 0; i < st.point_count(); ++i) {
        s.hair_bounds.grow(st.points[i]);
        points[i] = glm::vec4(st.points[i], st.thickness[i]);
        colors[i] = glm::vec4(st.color[i], 1.0f - st.transparency[i]);
    }
    // Segments are submitted strand by strand, the strands in Morton order of their middle point:
    // strands near each other in space are drawn near each other in time, so one pixel's fragments
    // land close together in the node pool and the resolve's list walk stays in cache (the pool is
    // far larger than the caches of a CPU device). Blending is order-independent, so this changes
    // speed only.
    std::vector<uint32_t> order(st.strand_count());
    for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    if (spatial_order && !order.empty()) {
        glm::vec3 lo = geo.bounds.lo, ext = glm::max(geo.bounds.extent(), glm::vec3(1e-20f));
        auto spread = [](uint32_t v) {  // 10 bits -> every third bit
            v &= 0x3ff;
            v = (v | (v << 16)) & 0x030000ff;
            v = (v | (v << 8)) & 0x0300f00f;
            v = (v | (v << 4)) & 0x030c30c3;
            v = (v | (v << 2)) & 0x09249249;
            return v;
        };
        std::vector<uint32_t> key(order.size());
        for (uint32_t k = 0; k < order.size(); ++k) {
            glm::vec3 p = st.points[(st.first[k] + st.first[k + 1]) / 2];
            glm::uvec3 q = glm::uvec3(glm::clamp((p - lo) / ext, 0.0f, 1.0f) * 1023.0f);
            key[k] = spread(q.x) | (spread(q.y) << 1) | (spread(q.z) << 2);
        }
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
    }
    std::vector<glm::uvec2> segs, strand_segs;
    segs.reserve(st.segment_count());
    strand_segs.reserve(order.size());
    for (uint32_t k : order) {
        uint32_t a = st.first[k], b = st.first[k + 1];
        if (b > a + 1) strand_segs.emplace_back(uint32_t(segs.size()), b - a - 1);
        for (uint32_t i = a; i + 1 < b; ++i) {
            uint32_t flags = (i == a ? FF_SEG_ROOT : 0u) | (i + 2 == b ? FF_SEG_TIP : 0u);
            segs.emplace_back(i, k | flags);
        }
    }
    std::vector<gpu::GpuHairMaterial> hm;
    for (auto& m : geo.materials)
        hm.push_back({glm::vec4(m.ambient, 0.0f), glm::vec4(m.specular, m.shininess), glm::vec4(m.shift_rad, 0, 0, 0)});
    FF_TRY(pb, vk::upload_new(ctx, std::span<const glm::vec4>(points), 0, "hair points"));
    FF_TRY(cb, vk::upload_new(ctx, std::span<const glm::vec4>(colors), 0, "hair colours"));
    FF_TRY(sb, vk::upload_new(ctx, std::span<const glm::uvec2>(segs), 0, "hair segments"));
    FF_TRY(smb, vk::upload_new(ctx, std::span<const uint32_t>(geo.strand_material), 0, "strand materials"));
    s.drawn_strand_count = uint32_t(strand_segs.size());

    // The full-detail draw list: every segment with its neighbours (GpuDrawSegment), width scale 1.
    std::vector<gpu::GpuDrawSegment> draw(segs.size());
    for (size_t i = 0; i < segs.size(); ++i) {
        uint32_t a = segs[i].x, flags = segs[i].y;
        uint32_t back = (flags & FF_SEG_ROOT) ? 0u : 1u, ahead = (flags & FF_SEG_TIP) ? 0u : 1u;
        draw[i].v = glm::uvec4(a, flags, 1u | (back << 8) | (ahead << 16), std::bit_cast<uint32_t>(1.0f));
    }
    FF_TRY(dsb, vk::upload_new(ctx, std::span<const gpu::GpuDrawSegment>(draw), 0, "draw segments"));
    FF_TRY(dst, vk::upload_new(ctx, std::span<const glm::uvec2>(strand_segs), 0, "draw strands"));
    s.full.segments = std::move(dsb);
    s.full.strands = std::move(dst);
    s.full.capacity_segments = uint32_t(segs.size());
    s.full.capacity_strands = uint32_t(strand_segs.size());
    FF_TRY(hmb, vk::upload_new(ctx, std::span<const gpu::GpuHairMaterial>(hm), 0, "hair materials"));
    s.points = std::move(pb);
    s.colors = std::move(cb);
    s.segments = std::move(sb);
    s.strand_material = std::move(smb);
    s.hair_materials = std::move(hmb);
    s.cpu_segments = segs;
    s.cpu_points = points;
    s.point_count = uint32_t(points.size());
    s.segment_count = uint32_t(segs.size());
    s.strand_count = uint32_t(st.strand_count());
    return s;
}

Result<GpuScene> upload_scene(vk::Context& ctx, const SceneGeometry& geo, bool build_ray_query, bool spatial_order,
                              GpuScene* reuse_meshes) {
    if (auto ok = check_hair_budget(ctx, geo); !ok) return std::unexpected(ok.error());
    GpuScene s;
    s.bounds = geo.bounds;
    if (reuse_meshes && (!build_ray_query || !ctx.has_ray_query || reuse_meshes->has_tlas)) {
        // The same meshes as the scene before (a sequence whose strands change): their buffers, BVH and
        // acceleration structures are taken over, not built again.
        GpuScene& r = *reuse_meshes;
        s.tri_pos = std::move(r.tri_pos);
        s.tri_nrm = std::move(r.tri_nrm);
        s.mesh_materials = std::move(r.mesh_materials);
        s.bvh_nodes = std::move(r.bvh_nodes);
        s.bvh_prims = std::move(r.bvh_prims);
        s.triangle_count = r.triangle_count;
        s.blas = std::move(r.blas);
        s.tlas = std::move(r.tlas);
        s.has_tlas = r.has_tlas;
        s.cpu_triangles = std::move(r.cpu_triangles);
        r.triangle_count = 0;
        r.has_tlas = false;
        return upload_strands(ctx, geo, spatial_order, std::move(s));
    }

    // Triangles, flattened in mesh order; mesh m's triangles start at mesh_first[m].
    std::vector<glm::vec4> pos, nrm;
    std::vector<glm::vec3> soup;
    std::vector<gpu::GpuMeshMaterial> mats;
    std::vector<uint32_t> mesh_first;
    for (size_t m = 0; m < geo.meshes.size(); ++m) {
        const Mesh& mesh = geo.meshes[m];
        mesh_first.push_back(uint32_t(pos.size() / 3));
        mats.push_back({glm::vec4(mesh.color, 1.0f)});
        for (size_t i = 0; i < mesh.indices.size(); ++i) {
            uint32_t v = mesh.indices[i];
            pos.emplace_back(mesh.positions[v], i % 3 == 0 ? float(m) : 0.0f);
            nrm.emplace_back(mesh.normals[v], 0.0f);
            soup.push_back(mesh.positions[v]);
        }
    }
    s.triangle_count = uint32_t(pos.size() / 3);
    constexpr VkBufferUsageFlags as_input = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
    FF_TRY(tri_pos, vk::upload_new(ctx, std::span<const glm::vec4>(pos), as_input, "triangle positions"));
    FF_TRY(tri_nrm, vk::upload_new(ctx, std::span<const glm::vec4>(nrm), 0, "triangle normals"));
    FF_TRY(mm, vk::upload_new(ctx, std::span<const gpu::GpuMeshMaterial>(mats), 0, "mesh materials"));
    s.tri_pos = std::move(tri_pos);
    s.tri_nrm = std::move(tri_nrm);
    s.mesh_materials = std::move(mm);

    auto t0 = std::chrono::steady_clock::now();
    Bvh bvh = build_bvh(soup);
    s.bvh_build_ms = ms_since(t0);
    FF_TRY(nodes, vk::upload_new(ctx, std::span<const gpu::GpuBvhNode>(bvh.nodes), 0, "BVH nodes"));
    FF_TRY(prims, vk::upload_new(ctx, std::span<const uint32_t>(bvh.prims), 0, "BVH primitives"));
    s.bvh_nodes = std::move(nodes);
    s.bvh_prims = std::move(prims);

    if (build_ray_query && ctx.has_ray_query) {
        t0 = std::chrono::steady_clock::now();
        std::vector<VkAccelerationStructureInstanceKHR> instances;
        for (size_t m = 0; m < geo.meshes.size(); ++m) {
            uint32_t count = uint32_t(geo.meshes[m].triangle_count());
            if (count == 0) continue;
            VkAccelerationStructureGeometryKHR g{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
            g.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
            g.flags = VK_GEOMETRY_OPAQUE_BIT_KHR;
            auto& tri = g.geometry.triangles;
            tri.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR;
            tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
            tri.vertexData.deviceAddress = s.tri_pos.address + VkDeviceAddress(mesh_first[m]) * 3 * sizeof(glm::vec4);
            tri.vertexStride = sizeof(glm::vec4);
            tri.maxVertex = count * 3 - 1;
            tri.indexType = VK_INDEX_TYPE_NONE_KHR;
            FF_TRY(blas, build_as(ctx, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, g, count));
            VkAccelerationStructureInstanceKHR inst{};
            inst.transform.matrix[0][0] = inst.transform.matrix[1][1] = inst.transform.matrix[2][2] = 1.0f;
            inst.instanceCustomIndex = mesh_first[m];  // global id = custom index + primitive index
            inst.mask = 0xff;
            inst.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR | VK_GEOMETRY_INSTANCE_FORCE_OPAQUE_BIT_KHR;
            inst.accelerationStructureReference = blas.address;
            instances.push_back(inst);
            s.blas.push_back(std::move(blas));
        }
        FF_TRY(ibuf, vk::upload_new(ctx, std::span<const VkAccelerationStructureInstanceKHR>(instances), as_input,
                                    "TLAS instances"));
        VkAccelerationStructureGeometryKHR g{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
        g.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
        g.geometry.instances.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR;
        g.geometry.instances.data.deviceAddress = ibuf.address;
        FF_TRY(tlas, build_as(ctx, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, g, uint32_t(instances.size())));
        s.tlas = std::move(tlas);
        s.has_tlas = true;
        s.accel_build_ms = ms_since(t0);
    }

    s.cpu_triangles = std::move(soup);
    return upload_strands(ctx, geo, spatial_order, std::move(s));
}

}  // namespace ff
