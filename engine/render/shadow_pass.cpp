#include "render/shadow_pass.h"

#include <algorithm>
#include <bit>

#include "ff_shared.h"
#include "render/shader_interfaces.h"

namespace ff {

Result<ShadowPass> ShadowPass::create(vk::Context& ctx, uint32_t res, uint32_t hair_res, uint32_t lights,
                                      uint32_t dom_layers) {
    ShadowPass p;
    p.ctx_ = &ctx;
    p.res = res;
    p.hair_res = hair_res;
    p.lights = lights;
    // validate() (render/options.h) has checked the sizes against the device.
    FF_CHECK(res >= 16 && res <= ctx.properties.limits.maxImageDimension2D && hair_res >= 16);
    FF_CHECK_MSG(dom_layers > 0 || hair_res == res, "the binary composite needs the hair map at shadow_res");
    const uint64_t bytes = uint64_t(res) * res * std::max(lights, 1u) * sizeof(float);
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    FF_CHECK(bytes <= range);
    FF_TRY(mesh, vk::Buffer::create(ctx, bytes, 0, vk::Memory::gpu, "hairless shadow"));
    // The binary composite's hair map is at shadow_res (checked above). With deep opacity maps the
    // nearest hair depths are in their records: a placeholder keeps the binding valid.
    const uint64_t hair_bytes = uint64_t(hair_res) * hair_res * std::max(lights, 1u) * sizeof(float);
    FF_TRY(hair, vk::Buffer::create(ctx, dom_layers ? 16 : hair_bytes, 0, vk::Memory::gpu, "hair shadow"));
    FF_TRY(comp, vk::Buffer::create(ctx, bytes, 0, vk::Memory::gpu, "composite shadow"));
    p.mesh_depth = std::move(mesh);
    p.hair_depth = std::move(hair);
    p.composite = std::move(comp);
    // Deep opacity maps: without them a minimal placeholder keeps the bindings valid.
    p.dom_layers = dom_layers;
    uint64_t dom_bytes = dom_layers ? hair_bytes * FF_DOM_RECORD(dom_layers) : 16;
    FF_CHECK(dom_bytes <= range);
    FF_TRY(dom, vk::Buffer::create(ctx, dom_bytes, 0, vk::Memory::gpu, "deep opacity"));
    p.opacity = std::move(dom);
    FF_TRY(img, vk::Image::create(ctx, res, res, VK_FORMAT_D32_SFLOAT,
                                  VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                  VK_IMAGE_ASPECT_DEPTH_BIT, "shadow depth"));
    p.depth_image_ = std::move(img);
    FF_TRY(mesh_pipe, vk::Pipeline::depth_only(ctx, shaders::shadow_mesh, shaders::shadow_mesh_frag, VK_FORMAT_D32_SFLOAT));
    FF_TRY(hair_pipe, vk::Pipeline::compute(ctx, shaders::shadow_hair));
    FF_TRY(comp_pipe, vk::Pipeline::compute(ctx, shaders::shadow_composite));
    p.mesh_ = std::move(mesh_pipe);
    p.hair_ = std::move(hair_pipe);
    p.composite_ = std::move(comp_pipe);
    return p;
}

static void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    b.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_MEMORY_READ_BIT;
    b.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    b.dstAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_MEMORY_READ_BIT;
    b.oldLayout = from;
    b.newLayout = to;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.imageMemoryBarrierCount = 1;
    di.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &di);
}

void ShadowPass::record_mesh(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene) {
    if (scene.triangle_count == 0) {
        vkCmdFillBuffer(cmd, mesh_depth.handle, 0, VK_WHOLE_SIZE, std::bit_cast<uint32_t>(float(FF_SHADOW_EMPTY)));
    }
    for (uint32_t i = 0; i < lights && scene.triangle_count > 0; ++i) {
        image_barrier(cmd, depth_image_.handle, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth.imageView = depth_image_.view;
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        depth.clearValue.depthStencil = {float(FF_SHADOW_EMPTY), 0};
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {res, res}};
        ri.layerCount = 1;
        ri.pDepthAttachment = &depth;
        vkCmdBeginRendering(cmd, &ri);
        VkViewport vp{0, 0, float(res), float(res), 0.0f, 1.0f};
        VkRect2D sc{{0, 0}, {res, res}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        mesh_.bind(cmd, {vk::at(FF_B_FRAME, &frame), vk::at(FF_B_SHADOW_MESH_TRI_POS, &scene.tri_pos)});
        mesh_.push(cmd, gpu::GpuShadowMeshPush{i});
        vkCmdDraw(cmd, scene.triangle_count * 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
        // The depth image is copied into light i's slot of the hairless buffer, then reused.
        image_barrier(cmd, depth_image_.handle, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        VkBufferImageCopy copy{};
        copy.bufferOffset = VkDeviceSize(i) * res * res * sizeof(float);
        copy.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
        copy.imageExtent = {res, res, 1};
        vkCmdCopyImageToBuffer(cmd, depth_image_.handle, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, mesh_depth.handle, 1,
                               &copy);
    }
    vk::barrier(cmd);  // the composite reads the hairless maps
}

void ShadowPass::dispatch_hair(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t map_mode,
                               float thin_px) {
    const DrawList& l = scene.full;
    const uint32_t groups = std::min<uint32_t>((l.capacity_strands + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 65535u);
    for (uint32_t i = 0; i < lights; ++i) {
        using vk::at;
        hair_.bind(cmd, {at(FF_B_FRAME, &frame), at(FF_B_SHADOW_HAIR_POINTS, &scene.points),
                         at(FF_B_SHADOW_HAIR_SEGMENTS, &l.segments), at(FF_B_SHADOW_HAIR_HAIR, &hair_depth),
                         at(FF_B_SHADOW_HAIR_COLORS, &scene.colors), at(FF_B_SHADOW_HAIR_OPACITY, &opacity),
                         at(FF_B_SHADOW_HAIR_STRAND_SEGMENTS, &l.strands)});
        hair_.push(cmd, gpu::GpuShadowHairPush{i, l.capacity_strands, map_mode, hair_res, thin_px});
        vkCmdDispatch(cmd, groups, 1, 1);
    }
}

void ShadowPass::record_hair_depth(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, uint32_t mode,
                                   float thin_px) {
    FF_CHECK(mode != FF_HAIR_SHADOWS_DOM || dom_layers > 0);
    vkCmdFillBuffer(cmd, hair_depth.handle, 0, VK_WHOLE_SIZE, std::bit_cast<uint32_t>(float(FF_SHADOW_EMPTY)));
    if (dom_layers > 0) vkCmdFillBuffer(cmd, opacity.handle, 0, VK_WHOLE_SIZE, 0);
    vk::barrier(cmd);  // the clears land before the atomic writes
    // The binary composite's hair map (at the hairless map's resolution), or the deep-opacity
    // records' nearest depths.
    if (mode != FF_HAIR_SHADOWS_NONE && scene.segment_count > 0) {
        dispatch_hair(cmd, frame, scene, mode == FF_HAIR_SHADOWS_DOM ? FF_HAIR_MAP_DOM_NEAREST : FF_HAIR_MAP_DEPTH,
                      mode == FF_HAIR_SHADOWS_DOM ? thin_px : 0.0f);
        vk::barrier(cmd);  // the opacity layers are counted from the finished nearest depths
    }
}

void ShadowPass::record_hair_opacity(VkCommandBuffer cmd, const vk::Buffer& frame, const GpuScene& scene, float thin_px) {
    FF_CHECK(dom_layers > 0);
    if (scene.segment_count > 0) {
        dispatch_hair(cmd, frame, scene, FF_HAIR_MAP_OPACITY, thin_px);
        vk::barrier(cmd);  // the composite pass sums the layers
    }
}

void ShadowPass::record_composite(VkCommandBuffer cmd, uint32_t mode) {
    if (mode != FF_HAIR_SHADOWS_BINARY) {
        VkBufferCopy all{0, 0, mesh_depth.size};
        vkCmdCopyBuffer(cmd, mesh_depth.handle, composite.handle, 1, &all);
    }
    if (mode != FF_HAIR_SHADOWS_NONE) {
        // Binary: the min of both maps. Deep opacity: the layers' running sums.
        const uint32_t plane = mode == FF_HAIR_SHADOWS_DOM ? hair_res * hair_res : res * res;
        const gpu::GpuCompositePush push{plane * lights, mode, dom_layers};
        using vk::at;
        composite_.bind(cmd, {at(FF_B_COMPOSITE_MESH, &mesh_depth), at(FF_B_COMPOSITE_HAIR, &hair_depth),
                              at(FF_B_COMPOSITE_COMPOSITE, &composite), at(FF_B_COMPOSITE_OPACITY, &opacity)});
        composite_.push(cmd, push);
        vkCmdDispatch(cmd, std::min<uint32_t>((push.count + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 65535u), 1, 1);
    }
    vk::barrier(cmd);  // surfaces and strands read the composite
}

}  // namespace ff
