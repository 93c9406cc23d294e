// Small scene builders shared by the rendered-image tests.
#pragma once

#include <span>
#include <vector>

#include "render/settings.h"
#include "scene/scene_geometry.h"
#include "scene/shapes.h"
#include "support.h"

namespace ff::test {

// Builds a SceneGeometry directly: every strand attribute filled per point, bounds kept up to date.
struct GeoBuilder {
    SceneGeometry g;

    uint32_t material(glm::vec3 ambient, glm::vec3 specular = glm::vec3(0.0f), float shininess = 40.0f) {
        HairMaterial m;
        m.ambient = ambient;
        m.specular = specular;
        m.shininess = shininess;
        g.materials.push_back(m);
        return uint32_t(g.materials.size() - 1);
    }
    void strand(std::span<const glm::vec3> pts, float thickness, glm::vec3 color, float transparency,
                uint32_t mat) {
        for (auto& p : pts) {
            g.strands.points.push_back(p);
            g.strands.thickness.push_back(thickness);
            g.strands.color.push_back(color);
            g.strands.transparency.push_back(transparency);
            g.bounds.grow(p);
        }
        g.strands.first.push_back(uint32_t(g.strands.points.size()));
        g.strand_material.push_back(mat);
    }
    void mesh(Mesh m) {
        g.bounds.grow(bounds_of(m));
        g.meshes.push_back(std::move(m));
    }
};

// n segments from a to b.
inline std::vector<glm::vec3> line(glm::vec3 a, glm::vec3 b, int n) {
    std::vector<glm::vec3> p;
    for (int i = 0; i <= n; ++i) p.push_back(a + (b - a) * (float(i) / float(n)));
    return p;
}

// No lights, no ambient, transparent black background: the image is the matte of Ka-coloured hair.
inline Scene matte_scene(const CameraDesc& cam) {
    Scene s;
    s.camera = cam;
    s.background = glm::vec4(0.0f);
    s.ambient = glm::vec3(0.0f);
    return s;
}

// The surface tests' scene: the camera from eye to target at w x h, a transparent background, ambient 0.05 and a
// key light travelling down and toward -X, -Z (intensity 1).
inline Scene surface_scene(glm::vec3 eye, glm::vec3 target, uint32_t w, uint32_t h) {
    Scene s;
    s.camera.eye = eye;
    s.camera.target = target;
    s.camera.width = w;
    s.camera.height = h;
    s.background = glm::vec4(0.0f);
    s.ambient = glm::vec3(0.05f);
    LightDesc key;
    key.direction = glm::normalize(glm::vec3(-1.0f, -1.0f, -0.5f));
    s.lights = {key};
    return s;
}

// Full detail (no level of detail): the analytic tests measure individual strands exactly.
inline RenderSettings fast_settings() {
    RenderSettings r;
    r.shadow_res = 256;
    r.lod = false;
    return r;
}

// A camera straight above the ground (y = 0) so that world_width units fill w pixels, image right = +X and
// image up = -Z: pixel (x, y) centre is at world (-world_width/2 + (x + 0.5) * s, 0, -H/2 + (y + 0.5) * s).
inline CameraDesc ground_camera(uint32_t w, uint32_t h, float world_width) {
    CameraDesc c = square_camera(w, h, world_width);
    c.eye = glm::vec3(0.0f, 1000.0f, 0.0f);
    c.target = glm::vec3(0.0f);
    c.up = glm::vec3(0.0f, 0.0f, -1.0f);
    return c;
}

// The ground seen from straight above (ground_camera, one unit per pixel), ambient 0.1, and one
// directional light at 45 degrees travelling down and toward +Z; the ground plane has the given
// albedo and size and is already in b.
inline Scene lit_ground(uint32_t w, uint32_t h, glm::vec3 albedo, glm::vec2 plane_size, GeoBuilder& b) {
    Scene s = matte_scene(ground_camera(w, h, float(w)));
    s.ambient = glm::vec3(0.1f);
    LightDesc l;
    l.direction = glm::normalize(glm::vec3(0.0f, -1.0f, 1.0f));
    s.lights = {l};
    Mesh plane = make_plane(plane_size);
    plane.color = albedo;
    b.mesh(plane);
    return s;
}

}  // namespace ff::test
