// The viewer's window output: a swapchain on the renderer's own vk::Context, fed by copying a
// host-side 8-bit sRGB picture into each acquired image, with an optional overlay (the ImGui panel)
// drawn on top in a render pass. Pure Vulkan: the window system only supplies the VkSurfaceKHR.
#pragma once

#include <functional>
#include <vector>

#include "vk/resources.h"

namespace ff {

class Swapchain {
public:
    // extent: the framebuffer size the window reports (used where the surface leaves it to us).
    static Result<std::unique_ptr<Swapchain>> create(vk::Context& ctx, VkSurfaceKHR surface, VkExtent2D extent);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Rebuilds the swapchain for a new size (the render pass, and so the overlay's pipeline, survive).
    Result<void> recreate(VkExtent2D extent);

    enum class Status { ok, out_of_date };
    // Shows one picture: `pixels` holds extent.width * extent.height texels of 4 bytes in the swapchain's
    // byte order (bgra() tells which), row 0 at the top; `overlay` records draws inside the render pass.
    // out_of_date: the caller recreates the swapchain and presents again.
    Result<Status> present(const uint8_t* pixels, const std::function<void(VkCommandBuffer)>& overlay);

    bool bgra() const { return bgra_; }
    VkExtent2D extent() const { return extent_; }
    VkRenderPass render_pass() const { return render_pass_; }
    uint32_t min_image_count() const { return min_images_; }
    uint32_t image_count() const { return uint32_t(images_.size()); }

private:
    Swapchain() = default;
    void destroy_images();

    vk::Context* ctx_ = nullptr;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkSwapchainKHR handle_ = VK_NULL_HANDLE;
    VkSurfaceFormatKHR format_{};
    VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
    VkExtent2D extent_{};
    bool bgra_ = true;
    uint32_t min_images_ = 2;
    VkRenderPass render_pass_ = VK_NULL_HANDLE;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
    // One "rendering done" semaphore per image: a present may still wait on the one of the previous
    // frame when the next frame signals, so they cannot be shared (the validation layer checks this).
    std::vector<VkSemaphore> done_;
    VkSemaphore acquired_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;  // one frame in flight: the staging buffer is rewritten every frame
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    vk::Buffer staging_;
};

}  // namespace ff
