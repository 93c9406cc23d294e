// The deep opacity maps' placement in a light's view (render/frame_constants.h): the window that
// zooms onto the hair and the geometric layer growth, checked against their definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "render/frame_constants.h"

namespace ff {
namespace {

// Hair-map (u, v) of world point p, by the GpuLight contract (ff_shared.h), in double.
glm::dvec2 hair_uv(const gpu::GpuLight& L, glm::vec3 p) {
    glm::dvec3 rel = glm::dvec3(p) - glm::dvec3(glm::vec3(L.origin));
    double z = glm::dot(rel, glm::dvec3(glm::vec3(L.direction)));
    glm::dvec2 uv(glm::dot(rel, glm::dvec3(glm::vec3(L.axis_x))) * L.axis_x.w,
                  glm::dot(rel, glm::dvec3(glm::vec3(L.axis_y))) * L.axis_y.w);
    if (uint32_t(L.origin.w) == FF_LIGHT_SPOT) uv /= z;
    return (uv - glm::dvec2(L.hair_map.x, L.hair_map.y)) * double(L.hair_map.z);
}

Bounds box(glm::vec3 lo, glm::vec3 hi) {
    Bounds b;
    b.grow(lo);
    b.grow(hi);
    return b;
}

gpu::GpuLight dom_light(const LightDesc& d, const Bounds& scene, const Bounds& hair, uint32_t res, uint32_t hair_res) {
    Scene s;
    s.lights = {d};
    RenderSettings r;
    r.shadow_res = res;
    r.hair_shadow_mode = HairShadowMode::dom;
    r.dom_res = hair_res;
    return make_frame(s, scene, hair, r, 0).lights[0];
}

// Every corner of the hair's bounds lands inside the window, the window zooms in (the hair is a
// small part of the scene), a hair texel's size is the hairless texel's over (zoom * res ratio), and
// the window is no larger than needed: some corner lies near its edge.
TEST(LightMaps, HairWindowHoldsTheHairAndZoomsOntoIt) {
    const Bounds scene = box({-12, -1, -12}, {12, 3, 12});
    const Bounds hair = box({-0.4f, 1.0f, -0.3f}, {0.4f, 2.0f, 0.5f});
    LightDesc spot;
    spot.type = LightType::spot;
    spot.position = {1.5f, 4.0f, 2.0f};
    spot.direction = glm::normalize(glm::vec3(-1.5f, -2.5f, -2.0f));
    spot.cone_deg = 40.0f;
    LightDesc sun;
    sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, 0.2f));
    for (const LightDesc& d : {spot, sun}) {
        const gpu::GpuLight L = dom_light(d, scene, hair, 2048, 1024);
        EXPECT_GT(L.hair_map.z, 1.5f) << "the window should zoom onto the small hair";
        EXPECT_NEAR(L.hair_map.w, 2.0f / L.hair_map.z, 1e-6f);
        EXPECT_EQ(L.shadow.w, 1024u);
        double edge = 0.0;
        for (int c = 0; c < 8; ++c) {
            glm::dvec2 uv = hair_uv(L, hair.corner(c));
            EXPECT_LE(std::abs(uv.x), 1.0) << "corner " << c;
            EXPECT_LE(std::abs(uv.y), 1.0) << "corner " << c;
            edge = std::max(edge, std::max(std::abs(uv.x), std::abs(uv.y)));
        }
        EXPECT_GT(edge, 0.98) << "the window is larger than the hair needs";
    }
    // Hair reaching behind a spot light has no bounded image: the whole view.
    const gpu::GpuLight behind = dom_light(spot, scene, box({-0.4f, 1.0f, -0.3f}, {3.0f, 6.0f, 4.0f}), 2048, 1024);
    EXPECT_EQ(behind.hair_map.z, 1.0f);
    EXPECT_EQ(behind.hair_map.x, 0.0f);
    // The binary composite shares the hairless map's projection.
    Scene s;
    s.lights = {spot};
    RenderSettings r;
    r.hair_shadow_mode = HairShadowMode::binary;
    const gpu::GpuLight bin = make_frame(s, scene, hair, r, 0).lights[0];
    EXPECT_EQ(bin.hair_map, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
    EXPECT_EQ(bin.shadow.w, bin.shadow.y);
}

// first * (g^L - 1) / (g - 1) spans the depth; uniform layers when they already reach it.
TEST(LightMaps, LayerGrowthSpansTheHairDepth) {
    for (uint32_t layers : {2u, 4u, 8u}) {
        for (double ratio : {10.0, 100.0, 3000.0}) {
            const float first = 1e-3f, depth = float(first * ratio);
            if (ratio <= layers) continue;
            const double g = dom_growth_for(first, depth, layers);
            EXPECT_GT(g, 1.0);
            const double span = first * (std::pow(g, double(layers)) - 1.0) / (g - 1.0);
            EXPECT_NEAR(span / depth, 1.0, 1e-4) << layers << " layers, depth / first " << ratio;
        }
        EXPECT_EQ(dom_growth_for(0.1f, 0.1f * float(layers), layers), 1.0f);
        EXPECT_EQ(dom_growth_for(0.1f, 0.05f, layers), 1.0f);
    }
    EXPECT_LT(dom_growth_for(1e-3f, 0.1f, 4), dom_growth_for(1e-3f, 0.2f, 4)) << "deeper hair, faster growth";
}

}  // namespace
}  // namespace ff
