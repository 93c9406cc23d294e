#include "view/swapchain.h"

#include <algorithm>
#include <cstring>

namespace ff {

Result<std::unique_ptr<Swapchain>> Swapchain::create(vk::Context& ctx, VkSurfaceKHR surface, VkExtent2D extent) {
    std::unique_ptr<Swapchain> s(new Swapchain());
    s->ctx_ = &ctx;
    s->surface_ = surface;

    VkBool32 supported = VK_FALSE;
    FF_VK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical, ctx.queue_family, surface, &supported));
    if (!supported) return fail("vulkan: " + ctx.device_name + " cannot present to this window from its queue");

    // The picture arrives already sRGB-encoded, so a UNORM format shows it as is, and ImGui (whose
    // colours are sRGB values) blends the way it was designed for. An _SRGB format would still show
    // the copied bytes correctly (a copy does no conversion); only the panel would look paler.
    uint32_t n = 0;
    FF_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, surface, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    FF_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, surface, &n, formats.data()));
    const VkFormat wanted[] = {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_SRGB,
                               VK_FORMAT_R8G8B8A8_SRGB};
    bool found = false;
    for (VkFormat f : wanted) {
        for (auto& sf : formats) {
            if (sf.format == f && sf.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                s->format_ = sf;
                found = true;
                break;
            }
        }
        if (found) break;
    }
    if (!found) return fail("vulkan: the window offers no 8-bit RGBA/BGRA surface format");
    s->bgra_ = s->format_.format == VK_FORMAT_B8G8R8A8_UNORM || s->format_.format == VK_FORMAT_B8G8R8A8_SRGB;

    // FIFO is always there; mailbox, where offered, lets a slow frame show without waiting for vsync.
    FF_VK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, surface, &n, nullptr));
    std::vector<VkPresentModeKHR> modes(n);
    FF_VK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical, surface, &n, modes.data()));
    if (std::find(modes.begin(), modes.end(), VK_PRESENT_MODE_MAILBOX_KHR) != modes.end())
        s->present_mode_ = VK_PRESENT_MODE_MAILBOX_KHR;

    // The picture is copied in (TRANSFER_DST), then the overlay's render pass loads it, draws and
    // leaves the image ready to present.
    VkAttachmentDescription color{};
    color.format = s->format_.format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = 1;
    rpi.pAttachments = &color;
    rpi.subpassCount = 1;
    rpi.pSubpasses = &sub;
    rpi.dependencyCount = 1;
    rpi.pDependencies = &dep;
    FF_VK(vkCreateRenderPass(ctx.device, &rpi, nullptr, &s->render_pass_));

    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    FF_VK(vkCreateSemaphore(ctx.device, &sci, nullptr, &s->acquired_));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    FF_VK(vkCreateFence(ctx.device, &fci, nullptr, &s->fence_));
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = ctx.queue_family;
    FF_VK(vkCreateCommandPool(ctx.device, &pci, nullptr, &s->pool_));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = s->pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    FF_VK(vkAllocateCommandBuffers(ctx.device, &ai, &s->cmd_));

    auto ok = s->recreate(extent);
    if (!ok) return std::unexpected(ok.error());
    return s;
}

void Swapchain::destroy_images() {
    for (auto fb : framebuffers_) vkDestroyFramebuffer(ctx_->device, fb, nullptr);
    for (auto v : views_) vkDestroyImageView(ctx_->device, v, nullptr);
    framebuffers_.clear();
    views_.clear();
    images_.clear();
}

Result<void> Swapchain::recreate(VkExtent2D extent) {
    VkDevice dev = ctx_->device;
    // Everything that used the old images (the last present's copy and overlay) must be finished.
    FF_VK(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX));
    FF_VK(vkDeviceWaitIdle(dev));

    VkSurfaceCapabilitiesKHR caps;
    FF_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_->physical, surface_, &caps));
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        return fail("vulkan: the window's images cannot be copied to (no TRANSFER_DST usage)");
    VkExtent2D e = caps.currentExtent;
    if (e.width == UINT32_MAX) {
        e.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        e.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (e.width == 0 || e.height == 0) return fail("vulkan: the window has no area (minimized)");
    uint32_t count = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);

    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface_;
    ci.minImageCount = count;
    ci.imageFormat = format_.format;
    ci.imageColorSpace = format_.colorSpace;
    ci.imageExtent = e;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                          ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                          : caps.currentTransform;
    ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
    ci.presentMode = present_mode_;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = handle_;
    VkSwapchainKHR next = VK_NULL_HANDLE;
    VkResult r = vkCreateSwapchainKHR(dev, &ci, nullptr, &next);
    if (r != VK_SUCCESS) return fail(std::string("vulkan: cannot create the swapchain (") + vk::result_name(r) + ")");
    destroy_images();
    if (handle_) vkDestroySwapchainKHR(dev, handle_, nullptr);
    handle_ = next;
    extent_ = e;
    min_images_ = std::max(caps.minImageCount, 2u);

    uint32_t n = 0;
    FF_VK(vkGetSwapchainImagesKHR(dev, handle_, &n, nullptr));
    images_.resize(n);
    FF_VK(vkGetSwapchainImagesKHR(dev, handle_, &n, images_.data()));
    for (VkImage img : images_) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format_.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        FF_VK(vkCreateImageView(dev, &vi, nullptr, &view));
        views_.push_back(view);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = render_pass_;
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = e.width;
        fi.height = e.height;
        fi.layers = 1;
        VkFramebuffer fb;
        FF_VK(vkCreateFramebuffer(dev, &fi, nullptr, &fb));
        framebuffers_.push_back(fb);
    }
    // Semaphores are only ever added: one may still be waited on by a present of the old swapchain.
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    while (done_.size() < images_.size()) {
        VkSemaphore sem;
        FF_VK(vkCreateSemaphore(dev, &sci, nullptr, &sem));
        done_.push_back(sem);
    }
    FF_TRY(staging, vk::Buffer::create(*ctx_, VkDeviceSize(e.width) * e.height * 4, 0, vk::Memory::host,
                                       "swapchain staging"));
    staging_ = std::move(staging);
    return {};
}

Result<Swapchain::Status> Swapchain::present(const uint8_t* pixels,
                                             const std::function<void(VkCommandBuffer)>& overlay) {
    VkDevice dev = ctx_->device;
    FF_VK(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX));
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(dev, handle_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return Status::out_of_date;
    if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR)
        return fail(std::string("vulkan: cannot acquire a window image (") + vk::result_name(r) + ")");
    FF_VK(vkResetFences(dev, 1, &fence_));
    std::memcpy(staging_.mapped, pixels, size_t(extent_.width) * extent_.height * 4);

    VkCommandBuffer cmd = cmd_;
    FF_VK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    FF_VK(vkBeginCommandBuffer(cmd, &bi));
    // UNDEFINED: the previous contents are overwritten whole. The source stage is the one the
    // acquire semaphore is waited at, which chains this barrier after the presentation engine's read.
    VkImageMemoryBarrier to_dst{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    to_dst.srcAccessMask = 0;
    to_dst.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    to_dst.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    to_dst.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    to_dst.srcQueueFamilyIndex = to_dst.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    to_dst.image = images_[index];
    to_dst.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr,
                         1, &to_dst);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyBufferToImage(cmd, staging_.handle, images_[index], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    // The render pass takes TRANSFER_DST -> COLOR_ATTACHMENT (its external dependency orders it after
    // the copy) and ends in PRESENT_SRC.
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = render_pass_;
    rb.framebuffer = framebuffers_[index];
    rb.renderArea = {{0, 0}, extent_};
    vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
    if (overlay) overlay(cmd);
    vkCmdEndRenderPass(cmd);
    FF_VK(vkEndCommandBuffer(cmd));

    VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &acquired_;
    si.pWaitDstStageMask = &wait_stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &done_[index];
    FF_VK(vkQueueSubmit(ctx_->queue, 1, &si, fence_));

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &done_[index];
    pi.swapchainCount = 1;
    pi.pSwapchains = &handle_;
    pi.pImageIndices = &index;
    r = vkQueuePresentKHR(ctx_->queue, &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return Status::out_of_date;
    if (r != VK_SUCCESS) return fail(std::string("vulkan: cannot present (") + vk::result_name(r) + ")");
    return Status::ok;
}

Swapchain::~Swapchain() {
    if (!ctx_) return;
    VkDevice dev = ctx_->device;
    vkDeviceWaitIdle(dev);
    staging_.reset();
    destroy_images();
    if (handle_) vkDestroySwapchainKHR(dev, handle_, nullptr);
    for (auto s : done_) vkDestroySemaphore(dev, s, nullptr);
    if (acquired_) vkDestroySemaphore(dev, acquired_, nullptr);
    if (fence_) vkDestroyFence(dev, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(dev, pool_, nullptr);
    if (render_pass_) vkDestroyRenderPass(dev, render_pass_, nullptr);
}

}  // namespace ff
