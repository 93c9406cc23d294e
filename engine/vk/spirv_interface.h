// What a compiled shader binds, read from its SPIR-V: the descriptor bindings of set 0 with their types, and
// the size of its push-constant block. Pipelines compare it with the layout C++ gives them (vk::Pipeline), and
// ff_check_shaders does so for every shader at build time, so that a binding or push constant declared one way
// in GLSL and another in C++ is an error, not a silently wrong frame.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"

namespace ff::vk {

struct SpirvInterface {
    std::map<uint32_t, VkDescriptorType> bindings;  // set 0
    uint32_t push_bytes = 0;                        // 0: no push-constant block
};

Result<SpirvInterface> reflect_spirv(const std::vector<uint32_t>& code);

// Whether `shader`'s SPIR-V binds exactly `types` at 0, 1, 2, ... and has a push-constant block of `push_bytes`
// (or none when 0): an error naming the shader and the first difference otherwise. Stages that share one layout
// (a vertex and a fragment shader) are merged by the caller.
Result<void> check_interface(const std::string& shader, const SpirvInterface& spirv,
                             const std::vector<VkDescriptorType>& types, uint32_t push_bytes);

}  // namespace ff::vk
