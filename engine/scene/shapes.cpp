#include "scene/shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/result.h"

namespace ff {

Mesh make_plane(glm::vec2 size) {
    const float hx = 0.5f * size.x, hz = 0.5f * size.y;
    Mesh mesh;
    mesh.name = "plane";
    mesh.positions = {{-hx, 0.0f, -hz}, {-hx, 0.0f, hz}, {hx, 0.0f, hz}, {hx, 0.0f, -hz}};
    mesh.normals.assign(4, glm::vec3(0.0f, 1.0f, 0.0f));
    // cross(v1 - v0, v2 - v0) = (0, 4 hx hz, 0): both triangles face +Y.
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

Mesh make_sphere(float radius, uint32_t bands) {
    FF_CHECK_MSG(radius > 0.0f && std::isfinite(radius), "make_sphere: radius must be positive");
    bands = std::max(bands, 2u);
    const uint32_t segments = 2 * bands;
    Mesh mesh;
    mesh.name = "sphere";
    // Vertex 0 = north pole, then bands - 1 rings of `segments` vertices from north to south, then the
    // south pole. Longitude runs so that (ring[j], ring[j + 1]) goes counter-clockwise seen from +Y.
    auto add = [&](glm::vec3 n) {
        mesh.normals.push_back(n);
        mesh.positions.push_back(radius * n);
    };
    add({0.0f, 1.0f, 0.0f});
    for (uint32_t i = 1; i < bands; ++i) {
        const double theta = std::numbers::pi * double(i) / double(bands);
        for (uint32_t j = 0; j < segments; ++j) {
            const double phi = 2.0 * std::numbers::pi * double(j) / double(segments);
            add(glm::vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                          float(-std::sin(theta) * std::sin(phi))));
        }
    }
    add({0.0f, -1.0f, 0.0f});

    const uint32_t south = uint32_t(mesh.positions.size()) - 1;
    auto ring = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * segments + j % segments; };  // i in [1, bands)
    mesh.indices.reserve(size_t(12) * bands * (bands - 1));
    for (uint32_t j = 0; j < segments; ++j) {
        mesh.indices.insert(mesh.indices.end(), {0u, ring(1, j), ring(1, j + 1)});
        for (uint32_t i = 1; i + 1 < bands; ++i) {
            const uint32_t a = ring(i, j), b = ring(i + 1, j), c = ring(i + 1, j + 1), d = ring(i, j + 1);
            mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
        }
        mesh.indices.insert(mesh.indices.end(), {ring(bands - 1, j), south, ring(bands - 1, j + 1)});
    }
    return mesh;
}

void apply_placement(Mesh& mesh, float scale, glm::vec3 translate) {
    for (glm::vec3& p : mesh.positions) p = p * scale + translate;
    if (scale < 0.0f) {
        // A uniform negative scale is a point reflection: the inverse transpose flips normals, and the
        // reflection turns counter-clockwise triangles clockwise, so swap two corners back.
        for (glm::vec3& n : mesh.normals) n = -n;
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    }
}

Bounds bounds_of(const Mesh& mesh) {
    Bounds b;
    for (const glm::vec3& p : mesh.positions) b.grow(p);
    return b;
}

}  // namespace ff
