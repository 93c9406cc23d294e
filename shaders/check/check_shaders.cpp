// ff_check_shaders: run by the build after the shaders are compiled. For every pass's shader, the bindings and
// push-constant block in its SPIR-V must be those its C++ interface describes (render/shader_interfaces.cpp, built
// from ff_shared.h); any difference is printed and fails the build. No device is needed.
#include <cstdio>

#include "render/shader_interfaces.h"
#include "vk/spirv_interface.h"

int main() {
    int bad = 0;
    auto check = [&](const std::string& name, const ff::vk::ShaderInterface& iface, ff::vk::SpirvInterface spirv) {
        auto ok = ff::vk::check_interface(name, spirv, iface.bindings, iface.push_bytes);
        if (!ok) {
            std::fprintf(stderr, "ff_check_shaders: error: %s\n", ok.error().message.c_str());
            ++bad;
        }
    };
    for (const ff::vk::ShaderInterface* iface : ff::shaders::all()) {
        auto code = ff::vk::load_spirv(iface->shader);
        auto spirv = code ? ff::vk::reflect_spirv(*code) : std::unexpected(code.error());
        if (!spirv) {
            std::fprintf(stderr, "ff_check_shaders: error: %s: %s\n", iface->shader.c_str(), spirv.error().message.c_str());
            ++bad;
            continue;
        }
        if (iface == &ff::shaders::shadow_mesh) {
            // Both stages share the layout.
            auto frag = ff::vk::load_spirv(ff::shaders::shadow_mesh_frag);
            auto f = frag ? ff::vk::reflect_spirv(*frag) : std::unexpected(frag.error());
            if (!f) {
                std::fprintf(stderr, "ff_check_shaders: error: %s: %s\n", ff::shaders::shadow_mesh_frag,
                             f.error().message.c_str());
                ++bad;
                continue;
            }
            for (auto& [b, t] : f->bindings) spirv->bindings.emplace(b, t);
        }
        check(iface->shader, *iface, *spirv);
    }
    if (bad == 0) std::printf("ff_check_shaders: %zu shader interfaces match their SPIR-V\n", ff::shaders::all().size());
    return bad ? 1 : 0;
}
