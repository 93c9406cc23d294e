#include "render/frame_constants.h"

#include <algorithm>
#include <bit>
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

// The range of dot(p - origin, dir) over the corners of b: its depth extent along a light.
static glm::vec2 depth_range(const Bounds& b, glm::vec3 origin, glm::vec3 dir) {
    glm::vec2 r(1e30f, -1e30f);
    for (int i = 0; i < 8; ++i) {
        float z = glm::dot(b.corner(i) - origin, dir);
        r = glm::vec2(std::min(r.x, z), std::max(r.y, z));
    }
    return r;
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
    g.shadow = glm::uvec4(offset, res, 0, res);
    g.hair_map = glm::vec4(0.0f, 0.0f, 1.0f, 1.0f);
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
        const glm::vec2 z = depth_range(b, l.position, dir);
        float far_ = std::max(z.y * 1.01f, 1e-3f);
        float near_ = std::max(z.x * 0.99f, far_ * 1e-4f);
        g.origin = glm::vec4(l.position, float(FF_LIGHT_SPOT));
        g.direction = glm::vec4(dir, std::cos(half));
        g.axis_x = glm::vec4(x, 1.0f / tan_half);
        g.axis_y = glm::vec4(y, 1.0f / tan_half);
        g.depth = glm::vec4(near_, far_, 2.0f * tan_half / float(res), 0.0f);
    }
    return g;
}

glm::vec4 hair_window(const gpu::GpuLight& g, const Bounds& hair) {
    const float ratio = float(g.shadow.y) / float(g.shadow.w);
    const glm::vec4 whole(0.0f, 0.0f, 1.0f, ratio);
    if (hair.empty()) return whole;
    const bool spot = uint32_t(g.origin.w) == FF_LIGHT_SPOT;
    const uint32_t res = g.shadow.w;
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (int c = 0; c < 8; ++c) {
        glm::vec3 rel = hair.corner(c) - glm::vec3(g.origin);
        float z = glm::dot(rel, glm::vec3(g.direction));
        // A corner at or behind a spot light's near plane: the hair's image is unbounded there.
        if (spot && z <= g.depth.x) return whole;
        glm::vec2 uv(glm::dot(rel, glm::vec3(g.axis_x)) * g.axis_x.w, glm::dot(rel, glm::vec3(g.axis_y)) * g.axis_y.w);
        if (spot) uv /= z;
        lo = glm::min(lo, uv);
        hi = glm::max(hi, uv);
    }
    lo = glm::max(lo, glm::vec2(-1.0f));
    hi = glm::min(hi, glm::vec2(1.0f));
    if (!(hi.x > lo.x && hi.y > lo.y)) return whole;
    // Square texels; two texels of margin so a strand's footprint stays inside.
    float half = 0.5f * std::max(hi.x - lo.x, hi.y - lo.y) * (1.0f + 4.0f / float(res));
    if (!(half < 1.0f)) return whole;
    glm::vec2 c = 0.5f * (lo + hi);
    return glm::vec4(c, 1.0f / half, ratio * half);
}

float dom_growth_for(float first, float depth, uint32_t layers) {
    if (layers <= 1 || !(first > 0.0f) || !(depth > first * float(layers))) return 1.0f;
    const double target = double(depth) / double(first);
    auto span = [&](double g) { return (std::pow(g, double(layers)) - 1.0) / (g - 1.0); };  // increasing in g
    double lo = 1.0 + 1e-9, hi = 2.0;
    while (span(hi) < target) hi *= 2.0;
    for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi);
        (span(mid) < target ? lo : hi) = mid;
    }
    return float(0.5 * (lo + hi));
}

uint32_t hair_shadows_code(const RenderSettings& s) {
    if (!s.hair_shadows) return FF_HAIR_SHADOWS_NONE;
    return s.hair_shadow_mode == HairShadowMode::dom ? FF_HAIR_SHADOWS_DOM : FF_HAIR_SHADOWS_BINARY;
}

gpu::GpuFrame make_frame(const Scene& scene, const Bounds& bounds, const Bounds& hair_bounds, const RenderSettings& s,
                         uint32_t surface_path) {
    gpu::GpuFrame f{};
    f.camera = make_camera(scene.camera);
    f.ambient = glm::vec4(scene.ambient, 0.0f);
    f.background = scene.background;
    uint32_t n = uint32_t(std::min<size_t>(scene.lights.size(), FF_MAX_LIGHTS));
    f.counts = glm::uvec4(n, surface_path, std::max(s.pcf, 1u), std::max(s.surface_spp, 1u));
    f.bias = glm::vec4(s.mesh_normal_offset, s.mesh_depth_bias, s.hair_depth_bias, s.dom_depth_bias);
    const uint32_t mode = hair_shadows_code(s);
    f.shadow_mode = glm::uvec4(mode, std::clamp<uint32_t>(s.dom_layers, 1, FF_DOM_MAX_LAYERS), std::max(s.dom_pcf, 1u), 0u);
    for (uint32_t i = 0; i < n; ++i) {
        f.lights[i] = make_light(scene.lights[i], bounds, s.shadow_res, i * s.shadow_res * s.shadow_res);
        gpu::GpuLight& g = f.lights[i];
        g.shadow.w = hair_map_res(s);
        // Deep-opacity layers: the first one shadow texel thick at the front of the hair (depth
        // resolution to match the map's lateral resolution), unless set; growing geometrically to
        // span the hair's depth along the light.
        const glm::vec2 z = hair_bounds.empty() ? glm::vec2(0.0f)
                                                : depth_range(hair_bounds, glm::vec3(g.origin), glm::vec3(g.direction));
        const bool spot = uint32_t(g.origin.w) == FF_LIGHT_SPOT;
        const float span = z.y > z.x ? z.y - z.x : 1.0f;
        float first = s.dom_spacing;
        if (mode == FF_HAIR_SHADOWS_DOM) g.hair_map = hair_window(g, hair_bounds);
        if (!(first > 0.0f)) first = (spot ? g.depth.z * std::max(z.x, g.depth.x) : g.depth.z) * g.hair_map.w;
        first = std::max(first, 1e-6f);
        g.depth.w = first / (g.depth.y - g.depth.x);
        g.shadow.z = std::bit_cast<uint32_t>(s.dom_growth >= 1.0f ? s.dom_growth : dom_growth_for(first, span, f.shadow_mode.y));
    }
    return f;
}

}  // namespace ff
