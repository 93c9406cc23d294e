// Built-in shapes and mesh placement.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "scene/geometry.h"

namespace ff {

// An XZ rectangle at y = 0 centred at the origin, size.x along X and size.y along Z, normal +Y:
// 4 vertices, 2 triangles, counter-clockwise seen from +Y.
Mesh make_plane(glm::vec2 size);

// A UV sphere centred at the origin with smooth (radial) normals: `bands` latitude bands (at least 2;
// smaller values are raised to 2) by 2 * bands longitude segments, one shared vertex at each pole, so
// 4 * bands * (bands - 1) triangles, counter-clockwise seen from outside. Requires radius > 0.
Mesh make_sphere(float radius, uint32_t bands);

// world = local * scale + translate (scene placement). A negative scale mirrors: normals are flipped and
// the winding reversed so that triangles stay counter-clockwise seen from the side their normals face.
void apply_placement(Mesh& mesh, float scale, glm::vec3 translate);

// The box around all positions (empty when there are none).
Bounds bounds_of(const Mesh& mesh);

}  // namespace ff
