#include "render/frame_constants.h"

#include <algorithm>
#include <cmath>

namespace ff {

gpu::GpuCamera make_camera(const CameraDesc& c) {
    gpu::GpuCamera g{};
    glm::vec3 f = glm::normalize(c.target - c.eye);
    glm::vec3 r = glm::normalize(glm::cross(f, c.up));
    glm::vec3 u = glm::cross(r, f);
    g.eye = glm::vec4(c.eye, std::tan(glm::radians(c.fov_y_deg) * 0.5f));
    g.forward = glm::vec4(f, float(c.width) / float(c.height));
    g.right = glm::vec4(r, 0.0f);
    g.up = glm::vec4(u, 0.0f);
    g.size = glm::uvec4(c.width, c.height, 0, 0);
    return g;
}

static void basis(glm::vec3 dir, glm::vec3& x, glm::vec3& y) {
    glm::vec3 helper = std::abs(dir.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    x = glm::normalize(glm::cross(helper, dir));
    y = glm::cross(dir, x);
}

gpu::GpuLight make_light(const LightDesc& l, const Bounds& bounds_in, uint32_t res, uint32_t offset) {
    gpu::GpuLight g{};
    Bounds b = bounds_in;
    if (b.empty()) {
        b.grow(glm::vec3(-1.0f));
        b.grow(glm::vec3(1.0f));
    }
    glm::vec3 dir = glm::normalize(l.direction);
    glm::vec3 x, y;
    basis(dir, x, y);
    g.radiance = glm::vec4(l.color * l.intensity, 0.0f);
    g.shadow = glm::uvec4(offset, res, 0, 0);
    if (l.type == LightType::directional) {
        glm::vec3 c = b.center();
        float r = std::max(0.5f * glm::length(b.extent()), 1e-4f) * 1.02f;
        g.origin = glm::vec4(c - dir * r, float(FF_LIGHT_DIRECTIONAL));
        g.direction = glm::vec4(dir, -1.0f);
        g.axis_x = glm::vec4(x, 1.0f / r);
        g.axis_y = glm::vec4(y, 1.0f / r);
        g.depth = glm::vec4(0.0f, 2.0f * r, 2.0f * r / float(res), 0.0f);
    } else {
        float half = glm::radians(l.cone_deg);
        // One texel of margin so the cone's edge is inside the map.
        float tan_half = std::tan(half) * (1.0f + 2.0f / float(res));
        float zmin = 1e30f, zmax = -1e30f;
        for (int i = 0; i < 8; ++i) {
            glm::vec3 corner((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
            float z = glm::dot(corner - l.position, dir);
            zmin = std::min(zmin, z);
            zmax = std::max(zmax, z);
        }
        float far_ = std::max(zmax * 1.01f, 1e-3f);
        float near_ = std::max(zmin * 0.99f, far_ * 1e-4f);
        g.origin = glm::vec4(l.position, float(FF_LIGHT_SPOT));
        g.direction = glm::vec4(dir, std::cos(half));
        g.axis_x = glm::vec4(x, 1.0f / tan_half);
        g.axis_y = glm::vec4(y, 1.0f / tan_half);
        g.depth = glm::vec4(near_, far_, 2.0f * tan_half / float(res), 0.0f);
    }
    return g;
}

gpu::GpuFrame make_frame(const Scene& scene, const Bounds& bounds, const Bounds& hair_bounds, const RenderSettings& s,
                         uint32_t surface_path) {
    gpu::GpuFrame f{};
    f.camera = make_camera(scene.camera);
    f.ambient = glm::vec4(scene.ambient, 0.0f);
    f.background = scene.background;
    uint32_t n = uint32_t(std::min<size_t>(scene.lights.size(), FF_MAX_LIGHTS));
    f.counts = glm::uvec4(n, surface_path, std::max(s.pcf, 1u), std::max(s.surface_spp, 1u));
    f.bias = glm::vec4(s.mesh_normal_offset, s.mesh_depth_bias, s.hair_depth_bias, 0.0f);
    uint32_t mode = !s.hair_shadows ? FF_HAIR_SHADOWS_NONE
                    : s.hair_shadow_mode == HairShadowMode::dom ? FF_HAIR_SHADOWS_DOM
                                                                : FF_HAIR_SHADOWS_BINARY;
    f.shadow_mode = glm::uvec4(mode, std::clamp<uint32_t>(s.dom_layers, 1, FF_DOM_MAX_LAYERS), 0, 0);
    float spacing = s.dom_spacing;
    if (!(spacing > 0.0f))
        spacing = hair_bounds.empty() ? 1.0f : std::max(glm::length(hair_bounds.extent()), 1e-6f) / (2.0f * float(f.shadow_mode.y));
    for (uint32_t i = 0; i < n; ++i) {
        f.lights[i] = make_light(scene.lights[i], bounds, s.shadow_res, i * s.shadow_res * s.shadow_res);
        f.lights[i].depth.w = spacing / (f.lights[i].depth.y - f.lights[i].depth.x);
    }
    return f;
}

}  // namespace ff
