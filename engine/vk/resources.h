// Move-only owners of Vulkan objects (buffers, images, pipelines, query pools). Each allocation
// gets its own VkDeviceMemory: a frame of filiform holds a dozen large buffers, not thousands of
// small ones, so a sub-allocator would buy nothing here.
#pragma once

#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vk/context.h"

namespace ff::vk {

enum class Memory { gpu, host };  // gpu: device-local (host-visible if the device allows); host: mappable

class Buffer {
public:
    Buffer() = default;
    Buffer(Buffer&& o) noexcept { *this = std::move(o); }
    Buffer& operator=(Buffer&& o) noexcept;
    ~Buffer() { reset(); }
    void reset();

    // Storage, transfer src/dst and device-address usage are always included.
    static Result<Buffer> create(Context& ctx, VkDeviceSize size, VkBufferUsageFlags extra_usage, Memory memory,
                                 const char* what);

    VkBuffer handle = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // non-null when host visible
    VkDeviceAddress address = 0;
    // Whether its memory is host memory of our own, in huge pages (Context::host_import_alignment).
    bool imported() const { return host_memory_ != nullptr; }

private:
    Context* ctx_ = nullptr;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize memory_bytes_ = 0;  // as allocated (imported: rounded to huge pages), for Context's live count
    void* host_memory_ = nullptr;    // imported host memory (Context::host_import_alignment), unmapped after the memory
    VkDeviceSize host_bytes_ = 0;
};

// Copies bytes into a buffer (directly when mapped, else through a staging buffer).
Result<void> upload(Context& ctx, Buffer& dst, const void* data, VkDeviceSize size, VkDeviceSize offset = 0);
Result<Buffer> upload_new(Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags extra_usage,
                          const char* what);
template <class T>
Result<Buffer> upload_new(Context& ctx, std::span<const T> data, VkBufferUsageFlags extra_usage, const char* what) {
    // Vulkan forbids zero-sized buffers; an empty array still gets a minimal one.
    std::vector<T> one(data.empty() ? 1 : 0);
    std::span<const T> src = data.empty() ? std::span<const T>(one) : data;
    return upload_new(ctx, src.data(), src.size_bytes(), extra_usage, what);
}
// Copies a buffer's contents back to the host.
void download(Context& ctx, const Buffer& src, void* data, VkDeviceSize size, VkDeviceSize offset = 0);

class Image {
public:
    Image() = default;
    Image(Image&& o) noexcept { *this = std::move(o); }
    Image& operator=(Image&& o) noexcept;
    ~Image() { reset(); }
    void reset();
    static Result<Image> create(Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
                                VkImageAspectFlags aspect, const char* what);

    VkImage handle = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    uint32_t width = 0, height = 0;
    VkFormat format = VK_FORMAT_UNDEFINED;

private:
    Context* ctx_ = nullptr;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize memory_bytes_ = 0;  // as allocated (the requirement's size), for Context's live count
};

// A resource bound at one binding of a push-descriptor set.
// A resource for one descriptor binding. Passes name the binding (at(FF_B_TILE_POINTS, &points), ff_shared.h);
// without an index, bindings are taken in order (the shader unit tests).
struct Binding {
    const Buffer* buffer = nullptr;
    VkAccelerationStructureKHR accel = VK_NULL_HANDLE;
    uint32_t index = ~0u;
};
inline Binding at(uint32_t index, const Buffer* buffer) { return {buffer, VK_NULL_HANDLE, index}; }
inline Binding at(uint32_t index, VkAccelerationStructureKHR accel) { return {nullptr, accel, index}; }

// A shader and the layout C++ gives it: one descriptor type per binding 0, 1, 2, ... of set 0, and the size
// of its push constants. render/shader_interfaces.cpp holds every pass's; the SPIR-V must agree with it.
struct ShaderInterface {
    std::string shader;                      // "strand_tile.comp"
    std::vector<VkDescriptorType> bindings;
    uint32_t push_bytes = 0;
};

// A pipeline whose single descriptor set (set 0) is a push-descriptor set of the given types,
// at bindings 0, 1, 2, ... in order, plus optional push constants.
class Pipeline {
public:
    Pipeline() = default;
    Pipeline(Pipeline&& o) noexcept { *this = std::move(o); }
    Pipeline& operator=(Pipeline&& o) noexcept;
    ~Pipeline() { reset(); }
    void reset();

    // spec: values of specialization constants 0, 1, 2, ... (32-bit each). The shader's SPIR-V must declare
    // exactly these bindings and a push-constant block of this size (vk/spirv_interface.h), else an error.
    static Result<Pipeline> compute(Context& ctx, const std::string& shader, std::vector<VkDescriptorType> bindings,
                                    uint32_t push_constant_bytes = 0, std::vector<uint32_t> spec = {});
    static Result<Pipeline> compute(Context& ctx, const ShaderInterface& shader, std::vector<uint32_t> spec = {}) {
        return compute(ctx, shader.shader, shader.bindings, shader.push_bytes, std::move(spec));
    }
    // A depth-only graphics pipeline with no vertex input (the vertex shader fetches from buffers); the
    // interface is the two stages' together.
    static Result<Pipeline> depth_only(Context& ctx, const ShaderInterface& vert, const std::string& frag,
                                       VkFormat depth_format);

    void bind(VkCommandBuffer cmd, std::span<const Binding> resources) const;
    void bind(VkCommandBuffer cmd, std::initializer_list<Binding> resources) const {
        bind(cmd, std::span<const Binding>(resources.begin(), resources.size()));
    }
    void push(VkCommandBuffer cmd, const void* data, uint32_t size) const;
    template <class T>
    void push(VkCommandBuffer cmd, const T& value) const {
        FF_CHECK_MSG(sizeof(T) == push_bytes_, "push constants of another size than the pipeline's");
        push(cmd, &value, sizeof(T));
    }

    VkPipeline handle = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipelineBindPoint bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;

private:
    Context* ctx_ = nullptr;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    std::vector<VkDescriptorType> types_;
    uint32_t push_bytes_ = 0;
    VkShaderStageFlags stages_ = 0;
};

// Loads build-time compiled SPIR-V (FF_SHADER_DIR, or $FF_SHADER_DIR at run time).
Result<std::vector<uint32_t>> load_spirv(const std::string& name);

// GPU timestamps around named passes of one submission.
class Timer {
public:
    Timer() = default;
    Timer(Timer&& o) noexcept { *this = std::move(o); }
    Timer& operator=(Timer&& o) noexcept;
    ~Timer() { reset(); }
    void reset();
    static Result<Timer> create(Context& ctx, uint32_t max_passes);

    void begin_frame(VkCommandBuffer cmd);       // resets the pool
    void begin(VkCommandBuffer cmd, const char* pass);
    void end(VkCommandBuffer cmd);
    // After the submission finished: milliseconds per pass, in recording order.
    std::vector<std::pair<std::string, double>> results() const;

private:
    Context* ctx_ = nullptr;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    uint32_t capacity_ = 0;
    std::vector<std::string> names_;
};

// One conservative execution + memory dependency between everything before and after. Passes say
// why they need it at each call; on lavapipe a finer-grained barrier would not run faster.
void barrier(VkCommandBuffer cmd);

}  // namespace ff::vk
