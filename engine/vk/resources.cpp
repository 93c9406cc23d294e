#include "vk/resources.h"

#include <algorithm>

#include <cstdlib>
#include <fstream>

#include <sys/mman.h>

#include "vk/spirv_interface.h"

namespace ff::vk {

// ---------------------------------------------------------------------------------------- Buffer

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(ctx_, o.ctx_);
        std::swap(handle, o.handle);
        std::swap(memory_, o.memory_);
        std::swap(memory_bytes_, o.memory_bytes_);
        std::swap(host_memory_, o.host_memory_);
        std::swap(host_bytes_, o.host_bytes_);
        std::swap(size, o.size);
        std::swap(mapped, o.mapped);
        std::swap(address, o.address);
    }
    return *this;
}

void Buffer::reset() {
    if (ctx_) {
        if (mapped) vkUnmapMemory(ctx_->device, memory_);
        if (handle) vkDestroyBuffer(ctx_->device, handle, nullptr);
        if (memory_) {
            vkFreeMemory(ctx_->device, memory_, nullptr);
            ctx_->note_device_memory(-int64_t(memory_bytes_));
        }
    }
    if (host_memory_) munmap(host_memory_, host_bytes_);
    host_memory_ = nullptr;
    host_bytes_ = 0;
    ctx_ = nullptr;
    handle = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    memory_bytes_ = 0;
    size = 0;
    mapped = nullptr;
    address = 0;
}

namespace {
// Buffers at least this large, on a CPU device that imports host memory, get memory of our own, aligned so that it
// can be backed by transparent huge pages (2 MiB) where Context::huge_pages asks for them: lavapipe's own
// allocations are shared-memory mappings, which the kernel backs with 4 KiB pages only.
constexpr VkDeviceSize FF_HUGE_PAGE = VkDeviceSize(2) << 20;

// `bytes` (a multiple of FF_HUGE_PAGE) of anonymous memory aligned to FF_HUGE_PAGE, marked for huge pages if `huge`;
// nullptr on failure. Mapped directly rather than from the heap, so that unmapping returns it to the system at once
// (a heap may keep it: AddressSanitizer's quarantine held hundreds of MiB of freed buffers).
void* map_host(VkDeviceSize bytes, bool huge) {
    const size_t span = size_t(bytes + FF_HUGE_PAGE);
    void* base = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED) return nullptr;
    const uintptr_t b = reinterpret_cast<uintptr_t>(base);
    const uintptr_t aligned = (b + FF_HUGE_PAGE - 1) / FF_HUGE_PAGE * FF_HUGE_PAGE;
    if (aligned > b) munmap(base, aligned - b);                                  // the unaligned head
    if (b + span > aligned + bytes) munmap(reinterpret_cast<void*>(aligned + bytes), b + span - aligned - bytes);
    void* p = reinterpret_cast<void*>(aligned);
    if (huge) madvise(p, size_t(bytes), MADV_HUGEPAGE);  // a hint: without transparent huge pages it is plain memory
    return p;
}
}  // namespace

Result<Buffer> Buffer::create(Context& ctx, VkDeviceSize size, VkBufferUsageFlags extra_usage, Memory memory,
                              const char* what) {
    FF_CHECK(size > 0);
    Buffer b;
    b.ctx_ = &ctx;
    b.size = size;
    const bool import = memory == Memory::gpu && ctx.host_import_alignment && size >= FF_HUGE_PAGE &&
                        FF_HUGE_PAGE % ctx.host_import_alignment == 0;
    VkExternalMemoryBufferCreateInfo ext{VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO};
    ext.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    if (import) bci.pNext = &ext;
    bci.size = size;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | extra_usage;
    bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkResult r = vkCreateBuffer(ctx.device, &bci, nullptr, &b.handle);
    if (r != VK_SUCCESS)
        return fail(std::string("vulkan: cannot create the ") + what + " buffer of " + std::to_string(size >> 20) +
                    " MiB (" + result_name(r) + ")");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.handle, &req);
    VkMemoryPropertyFlags required = memory == Memory::host
                                         ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                         : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    VkMemoryPropertyFlags preferred =
        memory == Memory::host ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = ctx.find_memory_type(req.memoryTypeBits, required, preferred);
    if (type == UINT32_MAX) return fail(std::string("vulkan: no memory type for the ") + what + " buffer");
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.pNext = &flags;
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = type;
    VkImportMemoryHostPointerInfoEXT host{VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT};
    if (import) {
        const VkDeviceSize bytes = (req.size + FF_HUGE_PAGE - 1) / FF_HUGE_PAGE * FF_HUGE_PAGE;
        void* p = map_host(bytes, ctx.huge_pages);
        VkMemoryHostPointerPropertiesEXT hp{VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
        uint32_t host_type = UINT32_MAX;
        if (p && ctx.get_host_pointer_properties(ctx.device, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT, p,
                                                 &hp) == VK_SUCCESS)
            host_type = ctx.find_memory_type(req.memoryTypeBits & hp.memoryTypeBits, required, preferred);
        if (host_type != UINT32_MAX) {
            b.host_memory_ = p;
            b.host_bytes_ = bytes;
            host.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
            host.pHostPointer = p;
            host.pNext = &flags;
            mai.pNext = &host;
            mai.allocationSize = bytes;
            mai.memoryTypeIndex = type = host_type;
        } else if (p) {
            munmap(p, size_t(bytes));  // (the buffer was made importable; plain memory binds to it as well)
        }
    }
    r = vkAllocateMemory(ctx.device, &mai, nullptr, &b.memory_);
    if (r != VK_SUCCESS)
        return fail(std::string("vulkan: out of memory allocating the ") + what + " buffer of " +
                    std::to_string(size >> 20) + " MiB (" + result_name(r) + ")");
    b.memory_bytes_ = mai.allocationSize;
    ctx.note_device_memory(int64_t(mai.allocationSize));
    FF_VK(vkBindBufferMemory(ctx.device, b.handle, b.memory_, 0));
    if (ctx.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
        FF_VK(vkMapMemory(ctx.device, b.memory_, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    VkBufferDeviceAddressInfo ai{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
    ai.buffer = b.handle;
    b.address = vkGetBufferDeviceAddress(ctx.device, &ai);
    return b;
}

Result<void> upload(Context& ctx, Buffer& dst, const void* data, VkDeviceSize size, VkDeviceSize offset) {
    FF_CHECK(offset + size <= dst.size);
    if (size == 0) return {};
    if (dst.mapped) {
        std::memcpy(static_cast<char*>(dst.mapped) + offset, data, size);
        return {};
    }
    FF_TRY(staging, Buffer::create(ctx, size, 0, Memory::host, "staging"));
    std::memcpy(staging.mapped, data, size);
    ctx.run([&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, offset, size};
        vkCmdCopyBuffer(cmd, staging.handle, dst.handle, 1, &c);
    });
    return {};
}

Result<Buffer> upload_new(Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags extra_usage,
                          const char* what) {
    FF_TRY(b, Buffer::create(ctx, size, extra_usage, Memory::gpu, what));
    auto r = upload(ctx, b, data, size);
    if (!r) return std::unexpected(r.error());
    return b;
}

void download(Context& ctx, const Buffer& src, void* data, VkDeviceSize size, VkDeviceSize offset) {
    FF_CHECK(offset + size <= src.size);
    if (src.mapped) {
        std::memcpy(data, static_cast<const char*>(src.mapped) + offset, size);
        return;
    }
    auto staging = Buffer::create(ctx, size, 0, Memory::host, "readback");
    FF_CHECK_MSG(staging.has_value(), "cannot allocate a readback buffer");
    ctx.run([&](VkCommandBuffer cmd) {
        VkBufferCopy c{offset, 0, size};
        vkCmdCopyBuffer(cmd, src.handle, staging->handle, 1, &c);
    });
    std::memcpy(data, staging->mapped, size);
}

// ----------------------------------------------------------------------------------------- Image

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(ctx_, o.ctx_);
        std::swap(handle, o.handle);
        std::swap(view, o.view);
        std::swap(memory_, o.memory_);
        std::swap(memory_bytes_, o.memory_bytes_);
        std::swap(width, o.width);
        std::swap(height, o.height);
        std::swap(format, o.format);
    }
    return *this;
}

void Image::reset() {
    if (ctx_) {
        if (view) vkDestroyImageView(ctx_->device, view, nullptr);
        if (handle) vkDestroyImage(ctx_->device, handle, nullptr);
        if (memory_) {
            vkFreeMemory(ctx_->device, memory_, nullptr);
            ctx_->note_device_memory(-int64_t(memory_bytes_));
        }
    }
    ctx_ = nullptr;
    handle = VK_NULL_HANDLE;
    view = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    memory_bytes_ = 0;
}

Result<Image> Image::create(Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
                            VkImageAspectFlags aspect, const char* what) {
    uint32_t limit = ctx.properties.limits.maxImageDimension2D;
    if (width == 0 || height == 0 || width > limit || height > limit)
        return fail(std::string("vulkan: ") + what + " image " + std::to_string(width) + "x" + std::to_string(height) +
                    " exceeds the device limit of " + std::to_string(limit));
    Image img;
    img.ctx_ = &ctx;
    img.width = width;
    img.height = height;
    img.format = format;
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = format;
    ici.extent = {width, height, 1};
    ici.mipLevels = 1;
    ici.arrayLayers = 1;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = usage;
    ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkResult r = vkCreateImage(ctx.device, &ici, nullptr, &img.handle);
    if (r != VK_SUCCESS) return fail(std::string("vulkan: cannot create the ") + what + " image (" + result_name(r) + ")");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, img.handle, &req);
    uint32_t type = ctx.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
    if (type == UINT32_MAX) type = ctx.find_memory_type(req.memoryTypeBits, 0, 0);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = type;
    r = vkAllocateMemory(ctx.device, &mai, nullptr, &img.memory_);
    if (r != VK_SUCCESS) return fail(std::string("vulkan: out of memory for the ") + what + " image (" + result_name(r) + ")");
    img.memory_bytes_ = req.size;
    ctx.note_device_memory(int64_t(req.size));
    FF_VK(vkBindImageMemory(ctx.device, img.handle, img.memory_, 0));
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img.handle;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = format;
    vci.subresourceRange = {aspect, 0, 1, 0, 1};
    FF_VK(vkCreateImageView(ctx.device, &vci, nullptr, &img.view));
    return img;
}

// -------------------------------------------------------------------------------------- Pipeline

Pipeline& Pipeline::operator=(Pipeline&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(ctx_, o.ctx_);
        std::swap(handle, o.handle);
        std::swap(layout, o.layout);
        std::swap(set_layout_, o.set_layout_);
        std::swap(types_, o.types_);
        std::swap(push_bytes_, o.push_bytes_);
        std::swap(bind_point, o.bind_point);
        std::swap(stages_, o.stages_);
    }
    return *this;
}

void Pipeline::reset() {
    if (ctx_) {
        if (handle) vkDestroyPipeline(ctx_->device, handle, nullptr);
        if (layout) vkDestroyPipelineLayout(ctx_->device, layout, nullptr);
        if (set_layout_) vkDestroyDescriptorSetLayout(ctx_->device, set_layout_, nullptr);
    }
    ctx_ = nullptr;
    handle = VK_NULL_HANDLE;
    layout = VK_NULL_HANDLE;
    set_layout_ = VK_NULL_HANDLE;
}

Result<std::vector<uint32_t>> load_spirv(const std::string& name) {
    const char* dir = std::getenv("FF_SHADER_DIR");
    std::string path = std::string(dir && *dir ? dir : FF_SHADER_DIR) + "/" + name + ".spv";
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) return fail(path + ": cannot open compiled shader (was the project built?)");
    auto bytes = size_t(f.tellg());
    if (bytes == 0 || bytes % 4) return fail(path + ": not a SPIR-V module");
    std::vector<uint32_t> code(bytes / 4);
    f.seekg(0);
    f.read(reinterpret_cast<char*>(code.data()), std::streamsize(bytes));
    return code;
}

static VkShaderModule make_module(Context& ctx, const std::vector<uint32_t>& code) {
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    smci.codeSize = code.size() * 4;
    smci.pCode = code.data();
    VkShaderModule m;
    FF_VK(vkCreateShaderModule(ctx.device, &smci, nullptr, &m));
    return m;
}

static void make_layouts(Context& ctx, const std::vector<VkDescriptorType>& types, VkShaderStageFlags stages,
                         uint32_t push_bytes, VkDescriptorSetLayout* set_layout, VkPipelineLayout* layout) {
    std::vector<VkDescriptorSetLayoutBinding> b(types.size());
    for (uint32_t i = 0; i < types.size(); ++i) b[i] = {i, types[i], 1, stages, nullptr};
    VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dl.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    dl.bindingCount = uint32_t(b.size());
    dl.pBindings = b.data();
    FF_VK(vkCreateDescriptorSetLayout(ctx.device, &dl, nullptr, set_layout));
    VkPushConstantRange pcr{stages, 0, push_bytes};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = set_layout;
    pl.pushConstantRangeCount = push_bytes ? 1 : 0;
    pl.pPushConstantRanges = &pcr;
    FF_VK(vkCreatePipelineLayout(ctx.device, &pl, nullptr, layout));
}

Result<Pipeline> Pipeline::compute(Context& ctx, const std::string& shader, std::vector<VkDescriptorType> bindings,
                                   uint32_t push_constant_bytes, std::vector<uint32_t> spec) {
    FF_TRY(code, load_spirv(shader));
    FF_TRY(reflected, reflect_spirv(code));
    if (auto ok = check_interface(shader, reflected, bindings, push_constant_bytes); !ok)
        return std::unexpected(ok.error());
    Pipeline p;
    p.ctx_ = &ctx;
    p.types_ = std::move(bindings);
    p.push_bytes_ = push_constant_bytes;
    p.stages_ = VK_SHADER_STAGE_COMPUTE_BIT;
    p.bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
    make_layouts(ctx, p.types_, p.stages_, push_constant_bytes, &p.set_layout_, &p.layout);
    VkShaderModule module = make_module(ctx, code);
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    std::vector<VkSpecializationMapEntry> entries(spec.size());
    for (uint32_t i = 0; i < spec.size(); ++i) entries[i] = {i, i * 4, 4};
    VkSpecializationInfo si{uint32_t(entries.size()), entries.data(), spec.size() * 4, spec.data()};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                  "main", spec.empty() ? nullptr : &si};
    cpci.layout = p.layout;
    VkResult r = vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &cpci, nullptr, &p.handle);
    vkDestroyShaderModule(ctx.device, module, nullptr);
    if (r != VK_SUCCESS) return fail(shader + ": cannot create compute pipeline (" + result_name(r) + ")");
    return p;
}

Result<Pipeline> Pipeline::depth_only(Context& ctx, const ShaderInterface& iface, const std::string& frag,
                                      VkFormat depth_format) {
    const std::string& vert = iface.shader;
    const uint32_t push_constant_bytes = iface.push_bytes;
    FF_TRY(vcode, load_spirv(vert));
    FF_TRY(fcode, load_spirv(frag));
    // The layout is both stages': the fragment shader's bindings join the vertex shader's.
    FF_TRY(vr, reflect_spirv(vcode));
    FF_TRY(fr, reflect_spirv(fcode));
    for (auto& [b, t] : fr.bindings) vr.bindings.emplace(b, t);
    vr.push_bytes = std::max(vr.push_bytes, fr.push_bytes);
    if (auto ok = check_interface(vert + " + " + frag, vr, iface.bindings, push_constant_bytes); !ok)
        return std::unexpected(ok.error());
    Pipeline p;
    p.ctx_ = &ctx;
    p.types_ = iface.bindings;
    p.push_bytes_ = push_constant_bytes;
    p.stages_ = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    p.bind_point = VK_PIPELINE_BIND_POINT_GRAPHICS;
    make_layouts(ctx, p.types_, p.stages_, push_constant_bytes, &p.set_layout_, &p.layout);
    VkShaderModule vm = make_module(ctx, vcode), fm = make_module(ctx, fcode);
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vm, "main", nullptr},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fm, "main", nullptr}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;  // surfaces are two-sided
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = 2;
    dy.pDynamicStates = dyn;
    VkPipelineRenderingCreateInfo rci{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rci.depthAttachmentFormat = depth_format;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gp.pNext = &rci;
    gp.stageCount = 2;
    gp.pStages = stages;
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pDepthStencilState = &ds;
    gp.pColorBlendState = &cb;
    gp.pDynamicState = &dy;
    gp.layout = p.layout;
    VkResult r = vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &gp, nullptr, &p.handle);
    vkDestroyShaderModule(ctx.device, vm, nullptr);
    vkDestroyShaderModule(ctx.device, fm, nullptr);
    if (r != VK_SUCCESS) return fail(vert + ": cannot create graphics pipeline (" + result_name(r) + ")");
    return p;
}

void Pipeline::bind(VkCommandBuffer cmd, std::span<const Binding> list) const {
    FF_CHECK_MSG(list.size() == types_.size(), "binding count does not match the pipeline layout");
    // Named bindings (vk::at) are put in binding order, each once; unnamed ones are in order already.
    std::vector<Binding> resources(list.begin(), list.end());
    if (list.size() > 0 && list.begin()->index != ~0u) {
        std::vector<Binding> ordered(types_.size());
        for (const Binding& b : list) {
            FF_CHECK_MSG(b.index < types_.size() && ordered[b.index].index == ~0u, "a binding index out of range or given twice");
            ordered[b.index] = b;
        }
        resources = std::move(ordered);
    }
    std::vector<VkWriteDescriptorSet> writes(types_.size());
    std::vector<VkDescriptorBufferInfo> infos(types_.size());
    std::vector<VkWriteDescriptorSetAccelerationStructureKHR> as(types_.size());
    uint32_t i = 0;
    for (const Binding& res : resources) {
        VkWriteDescriptorSet& w = writes[i];
        w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = i;
        w.descriptorCount = 1;
        w.descriptorType = types_[i];
        if (types_[i] == VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR) {
            FF_CHECK(res.accel != VK_NULL_HANDLE);
            as[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
            as[i].accelerationStructureCount = 1;
            as[i].pAccelerationStructures = &res.accel;
            w.pNext = &as[i];
        } else {
            FF_CHECK(res.buffer && res.buffer->handle);
            infos[i] = {res.buffer->handle, 0, VK_WHOLE_SIZE};
            w.pBufferInfo = &infos[i];
        }
        ++i;
    }
    vkCmdBindPipeline(cmd, bind_point, handle);
    ctx_->cmd_push_descriptor_set(cmd, bind_point, layout, 0, uint32_t(writes.size()), writes.data());
}

void Pipeline::push(VkCommandBuffer cmd, const void* data, uint32_t size) const {
    FF_CHECK_MSG(size == push_bytes_, "push constants of another size than the pipeline's");
    vkCmdPushConstants(cmd, layout, stages_, 0, size, data);
}

// ----------------------------------------------------------------------------------------- Timer

Timer& Timer::operator=(Timer&& o) noexcept {
    if (this != &o) {
        reset();
        std::swap(ctx_, o.ctx_);
        std::swap(pool_, o.pool_);
        std::swap(capacity_, o.capacity_);
        std::swap(names_, o.names_);
    }
    return *this;
}

void Timer::reset() {
    if (ctx_ && pool_) vkDestroyQueryPool(ctx_->device, pool_, nullptr);
    ctx_ = nullptr;
    pool_ = VK_NULL_HANDLE;
}

Result<Timer> Timer::create(Context& ctx, uint32_t max_passes) {
    Timer t;
    t.ctx_ = &ctx;
    t.capacity_ = max_passes * 2;
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = t.capacity_;
    FF_VK(vkCreateQueryPool(ctx.device, &q, nullptr, &t.pool_));
    return t;
}

void Timer::begin_frame(VkCommandBuffer cmd) {
    names_.clear();
    vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
}

void Timer::begin(VkCommandBuffer cmd, const char* pass) {
    FF_CHECK(names_.size() * 2 + 2 <= capacity_);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, uint32_t(names_.size() * 2));
    names_.emplace_back(pass);
}

void Timer::end(VkCommandBuffer cmd) {
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, uint32_t(names_.size() * 2 - 1));
}

std::vector<std::pair<std::string, double>> Timer::results() const {
    std::vector<std::pair<std::string, double>> out;
    if (names_.empty()) return out;
    std::vector<uint64_t> ticks(names_.size() * 2);
    FF_VK(vkGetQueryPoolResults(ctx_->device, pool_, 0, uint32_t(ticks.size()), ticks.size() * 8, ticks.data(), 8,
                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    double period_ms = ctx_->properties.limits.timestampPeriod * 1e-6;
    for (size_t i = 0; i < names_.size(); ++i)
        out.emplace_back(names_[i], double(ticks[2 * i + 1] - ticks[2 * i]) * period_ms);
    return out;
}

void barrier(VkCommandBuffer cmd) {
    VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    mb.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    mb.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
    mb.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    mb.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.memoryBarrierCount = 1;
    di.pMemoryBarriers = &mb;
    vkCmdPipelineBarrier2(cmd, &di);
}

}  // namespace ff::vk
