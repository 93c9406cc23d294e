#include "vk/context.h"

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string_view>

namespace ff::vk {

const char* result_name(VkResult r) {
    switch (r) {
        case VK_SUCCESS: return "VK_SUCCESS";
        case VK_NOT_READY: return "VK_NOT_READY";
        case VK_TIMEOUT: return "VK_TIMEOUT";
        case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
        case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
        case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
        case VK_ERROR_OUT_OF_DATE_KHR: return "VK_ERROR_OUT_OF_DATE_KHR";
        case VK_SUBOPTIMAL_KHR: return "VK_SUBOPTIMAL_KHR";
        case VK_ERROR_SURFACE_LOST_KHR: return "VK_ERROR_SURFACE_LOST_KHR";
        default: return "VkResult (other)";
    }
}

static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        static_cast<Context*>(user)->note_validation(data->pMessage);
    }
    return VK_FALSE;
}

void Context::note_validation(const char* message) {
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    validation_count_++;
    last_validation_ = message ? message : "";
    std::fprintf(stderr, "filiform: validation: %s\n", last_validation_.c_str());
}

static bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name) {
    for (auto& e : list)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

static bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
    std::unique_ptr<Context> ctx(new Context());
    ctx->validation = options.validation || env_flag("FF_VALIDATION");

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "filiform";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> layers;
    std::vector<const char*> extensions = options.instance_extensions;
    if (ctx->validation) {
        uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        vkEnumerateInstanceLayerProperties(&n, props.data());
        bool found = false;
        for (auto& p : props) found |= std::strcmp(p.layerName, "VK_LAYER_KHRONOS_validation") == 0;
        if (!found) return fail("vulkan: validation requested but VK_LAYER_KHRONOS_validation is not installed");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }

    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = uint32_t(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    VkDebugUtilsMessengerCreateInfoEXT dci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    dci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    dci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    dci.pfnUserCallback = debug_callback;
    dci.pUserData = ctx.get();
    if (ctx->validation) ici.pNext = &dci;
    VkResult r = vkCreateInstance(&ici, nullptr, &ctx->instance);
    if (r != VK_SUCCESS) return fail(std::string("vulkan: cannot create an instance (") + result_name(r) + ")");
    if (ctx->validation) {
        auto create = (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(ctx->instance, "vkCreateDebugUtilsMessengerEXT");
        FF_VK(create(ctx->instance, &dci, nullptr, &ctx->messenger_));
    }

    // Device selection: FF_DEVICE (substring of the name) if set, else discrete > integrated > other.
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(ctx->instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(ctx->instance, &count, devices.data());
    const char* wanted = std::getenv("FF_DEVICE");
    int best_score = -1;
    for (VkPhysicalDevice d : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        if (p.apiVersion < VK_API_VERSION_1_3) continue;
        uint32_t ne = 0;
        vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, nullptr);
        std::vector<VkExtensionProperties> exts(ne);
        vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, exts.data());
        if (!has_extension(exts, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME)) continue;
        int score = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
                    : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                             : 1;
        if (wanted && *wanted) score = std::strstr(p.deviceName, wanted) ? 10 : 0;
        if (score > best_score) {
            best_score = score;
            ctx->physical = d;
        }
    }
    if (!ctx->physical)
        return fail("vulkan: no device with Vulkan 1.3 and VK_KHR_push_descriptor (is mesa-vulkan-drivers installed?)");
    vkGetPhysicalDeviceProperties(ctx->physical, &ctx->properties);
    vkGetPhysicalDeviceMemoryProperties(ctx->physical, &ctx->memory);
    ctx->device_name = ctx->properties.deviceName;

    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qf(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &nq, qf.data());
    bool found_queue = false;
    for (uint32_t i = 0; i < nq; ++i) {
        if ((qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) &&
            qf[i].timestampValidBits > 0) {
            ctx->queue_family = i;
            found_queue = true;
            break;
        }
    }
    if (!found_queue) return fail("vulkan: " + ctx->device_name + " has no graphics+compute queue with timestamps");

    uint32_t ne = 0;
    vkEnumerateDeviceExtensionProperties(ctx->physical, nullptr, &ne, nullptr);
    std::vector<VkExtensionProperties> exts(ne);
    vkEnumerateDeviceExtensionProperties(ctx->physical, nullptr, &ne, exts.data());

    VkPhysicalDeviceAccelerationStructureFeaturesKHR as_query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayQueryFeaturesKHR rq_query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    as_query.pNext = &rq_query;
    VkPhysicalDeviceFeatures2 query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    query.pNext = &as_query;
    vkGetPhysicalDeviceFeatures2(ctx->physical, &query);
    ctx->has_ray_query = options.ray_query && has_extension(exts, VK_KHR_RAY_QUERY_EXTENSION_NAME) &&
                         has_extension(exts, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME) &&
                         has_extension(exts, VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME) &&
                         as_query.accelerationStructure && rq_query.rayQuery;

    std::vector<const char*> dev_ext = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (ctx->has_ray_query) {
        dev_ext.push_back(VK_KHR_RAY_QUERY_EXTENSION_NAME);
        dev_ext.push_back(VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME);
        dev_ext.push_back(VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
    }
    if (options.swapchain) dev_ext.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    // On a CPU device the device's memory is the host's: importing our own allocations lets them use huge pages
    // (lavapipe's own are shared-memory mappings, which the kernel backs with 4 KiB pages only), where asked.
    // Our own mappings are also unmapped, returned to the system, when a buffer is released.
    const char* huge_env = std::getenv("FF_HUGE_PAGES");
    const bool import_host = ctx->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU &&
                             has_extension(exts, VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
    ctx->huge_pages = import_host && (options.huge_pages || (huge_env && std::string_view(huge_env) == "1"));
    if (import_host) {
        dev_ext.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
        VkPhysicalDeviceExternalMemoryHostPropertiesEXT hp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT};
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &hp;
        vkGetPhysicalDeviceProperties2(ctx->physical, &p2);
        ctx->host_import_alignment = std::max<VkDeviceSize>(hp.minImportedHostPointerAlignment, 1);
    }

    VkPhysicalDeviceRayQueryFeaturesKHR rq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    rq.rayQuery = VK_TRUE;
    VkPhysicalDeviceAccelerationStructureFeaturesKHR asf{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    asf.accelerationStructure = VK_TRUE;
    asf.pNext = &rq;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.synchronization2 = VK_TRUE;
    f13.dynamicRendering = VK_TRUE;
    f13.maintenance4 = VK_TRUE;
    if (ctx->has_ray_query) f13.pNext = &asf;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.bufferDeviceAddress = VK_TRUE;
    f12.scalarBlockLayout = VK_TRUE;
    f12.hostQueryReset = VK_TRUE;
    f12.pNext = &f13;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.features.shaderInt64 = VK_FALSE;
    features.pNext = &f12;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = ctx->queue_family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci2{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci2.pNext = &features;
    dci2.queueCreateInfoCount = 1;
    dci2.pQueueCreateInfos = &qci;
    dci2.enabledExtensionCount = uint32_t(dev_ext.size());
    dci2.ppEnabledExtensionNames = dev_ext.data();
    r = vkCreateDevice(ctx->physical, &dci2, nullptr, &ctx->device);
    if (r != VK_SUCCESS) return fail("vulkan: cannot create a device on " + ctx->device_name + " (" + result_name(r) + ")");
    vkGetDeviceQueue(ctx->device, ctx->queue_family, 0, &ctx->queue);

#define FF_LOAD(member, name) ctx->member = (decltype(ctx->member))vkGetDeviceProcAddr(ctx->device, name)
    FF_LOAD(cmd_push_descriptor_set, "vkCmdPushDescriptorSetKHR");
    if (ctx->host_import_alignment) FF_LOAD(get_host_pointer_properties, "vkGetMemoryHostPointerPropertiesEXT");
    if (ctx->has_ray_query) {
        FF_LOAD(get_as_build_sizes, "vkGetAccelerationStructureBuildSizesKHR");
        FF_LOAD(create_as, "vkCreateAccelerationStructureKHR");
        FF_LOAD(destroy_as, "vkDestroyAccelerationStructureKHR");
        FF_LOAD(cmd_build_as, "vkCmdBuildAccelerationStructuresKHR");
        FF_LOAD(get_as_address, "vkGetAccelerationStructureDeviceAddressKHR");
    }
#undef FF_LOAD

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = ctx->queue_family;
    FF_VK(vkCreateCommandPool(ctx->device, &pci, nullptr, &ctx->pool_));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    FF_VK(vkCreateFence(ctx->device, &fci, nullptr, &ctx->fence_));
    return ctx;
}

void Context::run(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    FF_VK(vkAllocateCommandBuffers(device, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    FF_VK(vkBeginCommandBuffer(cmd, &bi));
    record(cmd);
    FF_VK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    FF_VK(vkQueueSubmit(queue, 1, &si, fence_));
    FF_VK(vkWaitForFences(device, 1, &fence_, VK_TRUE, UINT64_MAX));
    FF_VK(vkResetFences(device, 1, &fence_));
    vkFreeCommandBuffers(device, pool_, 1, &cmd);
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred) const {
    uint32_t fallback = UINT32_MAX;
    for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if (!(type_bits & (1u << i))) continue;
        VkMemoryPropertyFlags f = memory.memoryTypes[i].propertyFlags;
        if ((f & required) != required) continue;
        if ((f & preferred) == preferred) return i;
        if (fallback == UINT32_MAX) fallback = i;
    }
    return fallback;
}

Context::~Context() {
    if (device) {
        vkDeviceWaitIdle(device);
        if (fence_) vkDestroyFence(device, fence_, nullptr);
        if (pool_) vkDestroyCommandPool(device, pool_, nullptr);
        vkDestroyDevice(device, nullptr);
    }
    if (messenger_) {
        auto destroy = (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT");
        destroy(instance, messenger_, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
}

}  // namespace ff::vk
