// validate(): every check a RenderSettings must pass before a renderer is made (declared in options.h).
#include <algorithm>

#include "ff_shared.h"
#include "render/options.h"
#include "vk/context.h"

namespace ff {

static uint64_t dom_bytes(const RenderSettings& s, uint32_t lights) {
    return uint64_t(s.dom_res) * s.dom_res * std::max(lights, 1u) * sizeof(float) * FF_DOM_RECORD(s.dom_layers);
}

RenderSettings fit_to_device(const RenderSettings& settings, const vk::Context& ctx, uint32_t lights) {
    RenderSettings s = settings;
    // Without hair shadows there are no hair maps: none is made (the viewer's previews are such frames).
    if (!s.hair_shadows || !s.hair) s.hair_shadow_mode = HairShadowMode::binary;
    if (s.hair_shadow_mode != HairShadowMode::dom || !s.dom_res_auto) return s;
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    while (s.dom_res > 64 && dom_bytes(s, lights) > range) s.dom_res /= 2;
    return s;
}

Result<void> validate(const RenderSettings& s, const vk::Context& ctx, uint32_t lights) {
    if (auto ok = check_setting_ranges(s); !ok) return ok;
    if (s.surfaces == SurfacePath::rayquery && !ctx.has_ray_query)
        return fail("--surfaces: rayquery requested, but " + ctx.device_name +
                    " has no VK_KHR_ray_query + VK_KHR_acceleration_structure (use --surfaces bvh)");
    const uint64_t image = ctx.properties.limits.maxImageDimension2D;
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    if (s.shadow_res > image)
        return fail("--shadow-res: " + std::to_string(s.shadow_res) + " exceeds the device's largest image, " +
                    std::to_string(image));
    lights = std::max(lights, 1u);
    // Each shadow buffer holds a float per texel for every light in one storage buffer.
    const uint64_t bytes = uint64_t(s.shadow_res) * s.shadow_res * lights * sizeof(float);
    if (bytes > range)
        return fail("--shadow-res: " + std::to_string(lights) + " light(s) at " + std::to_string(s.shadow_res) +
                    "^2 need " + std::to_string(bytes >> 20) + " MiB per shadow buffer, over the device's storage buffer limit of " +
                    std::to_string(range >> 20) + " MiB");
    if (s.hair_shadow_mode == HairShadowMode::dom) {
        if (s.dom_res > image)
            return fail("--dom-res: " + std::to_string(s.dom_res) + " exceeds the device's largest image, " +
                        std::to_string(image));
        const uint64_t dom = dom_bytes(s, lights);
        if (dom > range)
            return fail("--dom-layers: " + std::to_string(s.dom_layers) + " deep-opacity layers for " +
                        std::to_string(lights) + " light(s) at " + std::to_string(s.dom_res) + "^2 need " +
                        std::to_string(dom >> 20) + " MiB, over the device's storage buffer limit of " +
                        std::to_string(range >> 20) + " MiB; lower --dom-res or --dom-layers");
    }
    return {};
}

}  // namespace ff
