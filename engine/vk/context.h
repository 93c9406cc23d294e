// Headless Vulkan: instance, device, one compute+graphics queue, command submission, and the
// validation-message counter the tests check. No window or surface is needed; the viewer adds a
// surface on top of the same context.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"

#define FF_VK(call)                                                                    \
    do {                                                                               \
        VkResult ff_vk_result_ = (call);                                               \
        if (ff_vk_result_ != VK_SUCCESS)                                               \
            ::ff::abort_check(#call, __FILE__, __LINE__, ::ff::vk::result_name(ff_vk_result_)); \
    } while (0)

namespace ff::vk {

const char* result_name(VkResult r);

struct ContextOptions {
    bool validation = false;  // also forced on by the environment variable FF_VALIDATION=1
    bool ray_query = true;    // use VK_KHR_ray_query when the device has it
    std::vector<const char*> instance_extensions;  // e.g. from glfwGetRequiredInstanceExtensions
    bool swapchain = false;                         // enable VK_KHR_swapchain on the device
    // On a CPU device with VK_EXT_external_memory_host, device buffers of 2 MiB or more live in host memory of our
    // own (vk::Buffer::create); this marks that memory for transparent huge pages. Off by default: on this
    // project's VMs it saved nothing measurable in warm frames and cost a one-shot frame 0.5-0.8 s of first
    // touches (README "How a frame is made"); the viewer's render worker turns it on. Also forced on by the
    // environment variable FF_HUGE_PAGES=1.
    bool huge_pages = false;
};

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory{};
    bool has_ray_query = false;  // VK_KHR_ray_query + VK_KHR_acceleration_structure enabled
    // A CPU device (lavapipe) with VK_EXT_external_memory_host: large buffers live in host memory of our own,
    // backed by transparent huge pages (vk::Buffer::create). 0: not used.
    VkDeviceSize host_import_alignment = 0;
    bool huge_pages = false;  // imported host memory is marked for transparent huge pages (ContextOptions::huge_pages)
    bool validation = false;
    std::string device_name;

    // Records commands into a one-shot command buffer, submits it and waits for it.
    void run(const std::function<void(VkCommandBuffer)>& record);

    // Messages of severity warning or error from the validation layer since start-up.
    uint32_t validation_messages() const { return validation_count_.load(); }
    const std::string& last_validation_message() const { return last_validation_; }
    void note_validation(const char* message);

    // Device memory held now by this context's buffers and images (vk::Buffer, vk::Image): bytes and
    // allocations. Frame statistics report it; the soak tests check that it stays flat.
    uint64_t device_memory_bytes() const { return device_bytes_.load(); }
    uint32_t device_allocations() const { return device_allocations_.load(); }
    void note_device_memory(int64_t bytes) {  // + on allocation, - on free
        device_bytes_ += uint64_t(bytes);
        if (bytes > 0) ++device_allocations_;
        else --device_allocations_;
    }

    uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const;

    // Extension entry points (loaded once).
    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
    PFN_vkGetMemoryHostPointerPropertiesEXT get_host_pointer_properties = nullptr;
    PFN_vkGetAccelerationStructureBuildSizesKHR get_as_build_sizes = nullptr;
    PFN_vkCreateAccelerationStructureKHR create_as = nullptr;
    PFN_vkDestroyAccelerationStructureKHR destroy_as = nullptr;
    PFN_vkCmdBuildAccelerationStructuresKHR cmd_build_as = nullptr;
    PFN_vkGetAccelerationStructureDeviceAddressKHR get_as_address = nullptr;

private:
    Context() = default;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    std::atomic<uint32_t> validation_count_{0};
    std::atomic<uint64_t> device_bytes_{0};
    std::atomic<uint32_t> device_allocations_{0};
    std::string last_validation_;
};

}  // namespace ff::vk
