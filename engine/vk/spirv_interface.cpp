#include "vk/spirv_interface.h"

#include <algorithm>
#include <functional>
#include <unordered_map>

namespace ff::vk {

namespace {

// The few SPIR-V opcodes, decorations and storage classes an interface needs (SPIR-V 1.6 specification).
enum : uint32_t {
    OpTypeInt = 21, OpTypeFloat = 22, OpTypeVector = 23, OpTypeMatrix = 24, OpTypeArray = 28, OpTypeStruct = 30,
    OpTypePointer = 32, OpConstant = 43, OpVariable = 59, OpDecorate = 71, OpMemberDecorate = 72,
    OpTypeAccelerationStructureKHR = 5341,
};
enum : uint32_t { DecBlock = 2, DecBufferBlock = 3, DecArrayStride = 6, DecBinding = 33, DecDescriptorSet = 34, DecOffset = 35 };
enum : uint32_t { ScUniformConstant = 0, ScUniform = 2, ScPushConstant = 9, ScStorageBuffer = 12 };

const char* type_name(VkDescriptorType t) {
    switch (t) {
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "a uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "a storage buffer";
        case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: return "an acceleration structure";
        default: return "another descriptor type";
    }
}

}  // namespace

Result<SpirvInterface> reflect_spirv(const std::vector<uint32_t>& code) {
    if (code.size() < 5 || code[0] != 0x07230203u) return fail("not a SPIR-V module");
    std::unordered_map<uint32_t, std::vector<uint32_t>> types;  // result id -> the instruction's words
    std::unordered_map<uint32_t, uint32_t> constants, binding, set, array_stride;
    std::unordered_map<uint32_t, std::map<uint32_t, uint32_t>> member_offset;
    std::unordered_map<uint32_t, bool> block, buffer_block;
    struct Var {
        uint32_t pointer, id, storage;
    };
    std::vector<Var> vars;
    for (size_t i = 5; i < code.size();) {
        const uint32_t words = code[i] >> 16, op = code[i] & 0xffffu;
        if (words == 0 || i + words > code.size()) return fail("truncated SPIR-V instruction");
        const uint32_t* w = &code[i];
        switch (op) {
            case OpTypeInt: case OpTypeFloat: case OpTypeVector: case OpTypeMatrix: case OpTypeArray:
            case OpTypeStruct: case OpTypePointer: case OpTypeAccelerationStructureKHR:
                types[w[1]] = std::vector<uint32_t>(w, w + words);
                break;
            case OpConstant:
                if (words >= 4) constants[w[2]] = w[3];
                break;
            case OpVariable:
                vars.push_back({w[1], w[2], w[3]});
                break;
            case OpDecorate:
                if (words >= 3 && w[2] == DecBlock) block[w[1]] = true;
                if (words >= 3 && w[2] == DecBufferBlock) buffer_block[w[1]] = true;
                if (words >= 4 && w[2] == DecBinding) binding[w[1]] = w[3];
                if (words >= 4 && w[2] == DecDescriptorSet) set[w[1]] = w[3];
                if (words >= 4 && w[2] == DecArrayStride) array_stride[w[1]] = w[3];
                break;
            case OpMemberDecorate:
                if (words >= 5 && w[3] == DecOffset) member_offset[w[1]][w[2]] = w[4];
                break;
            default: break;
        }
        i += words;
    }
    // Bytes a type occupies (for the push-constant block: scalars, vectors, arrays and structs of them).
    std::function<uint32_t(uint32_t, int)> size_of = [&](uint32_t id, int depth) -> uint32_t {
        auto t = types.find(id);
        if (t == types.end() || depth > 16) return 0;
        const std::vector<uint32_t>& w = t->second;
        switch (w[0] & 0xffffu) {
            case OpTypeInt: case OpTypeFloat: return w[2] / 8;
            case OpTypeVector: return w[3] * size_of(w[2], depth + 1);
            case OpTypeMatrix: return w[3] * size_of(w[2], depth + 1);
            case OpTypeArray: return constants[w[3]] * (array_stride.count(id) ? array_stride[id] : size_of(w[2], depth + 1));
            case OpTypeStruct: {
                uint32_t end = 0;
                for (uint32_t m = 0; m + 2 < w.size(); ++m)
                    end = std::max(end, member_offset[id][m] + size_of(w[m + 2], depth + 1));
                return end;
            }
            default: return 0;
        }
    };
    SpirvInterface out;
    for (const Var& v : vars) {
        auto p = types.find(v.pointer);
        if (p == types.end() || p->second.size() < 4) continue;
        const uint32_t pointee = p->second[3];
        const auto& pt = types[pointee];
        const uint32_t pointee_op = pt.empty() ? 0 : pt[0] & 0xffffu;
        if (v.storage == ScPushConstant) {
            out.push_bytes = size_of(pointee, 0);
            continue;
        }
        VkDescriptorType type;
        if (v.storage == ScStorageBuffer || (v.storage == ScUniform && buffer_block[pointee]))
            type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        else if (v.storage == ScUniform && block[pointee])
            type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        else if (v.storage == ScUniformConstant && pointee_op == OpTypeAccelerationStructureKHR)
            type = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
        else if (v.storage == ScUniformConstant)
            type = VK_DESCRIPTOR_TYPE_MAX_ENUM;  // an image or sampler: none of the passes binds one
        else
            continue;  // inputs, outputs, workgroup memory, private variables
        if (set.count(v.id) && set[v.id] != 0) return fail("a descriptor in set " + std::to_string(set[v.id]) + ", not 0");
        if (!binding.count(v.id)) return fail("a descriptor without a binding number");
        const uint32_t b = binding[v.id];
        if (out.bindings.count(b)) return fail("binding " + std::to_string(b) + " declared twice");
        out.bindings[b] = type;
    }
    return out;
}

Result<void> check_interface(const std::string& shader, const SpirvInterface& spirv,
                             const std::vector<VkDescriptorType>& types, uint32_t push_bytes) {
    const std::string where = shader + ": its C++ interface (render/shader_interfaces.cpp) ";
    for (uint32_t i = 0; i < types.size(); ++i) {
        auto b = spirv.bindings.find(i);
        if (b == spirv.bindings.end())
            return fail(where + "has " + type_name(types[i]) + " at binding " + std::to_string(i) +
                        ", which the shader does not declare");
        if (b->second != types[i])
            return fail(where + "has " + type_name(types[i]) + " at binding " + std::to_string(i) + ", the shader " +
                        type_name(b->second));
    }
    for (const auto& [index, type] : spirv.bindings)
        if (index >= types.size())
            return fail(where + "has " + std::to_string(types.size()) + " bindings, the shader declares " +
                        type_name(type) + " at binding " + std::to_string(index));
    if (spirv.push_bytes != push_bytes)
        return fail(where + "pushes " + std::to_string(push_bytes) + " bytes of constants, the shader's block holds " +
                    std::to_string(spirv.push_bytes));
    return {};
}

}  // namespace ff::vk
