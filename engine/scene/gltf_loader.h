// glTF 2.0 (.gltf with external or embedded buffers, and .glb) to world-space triangle meshes.
#pragma once

#include <filesystem>
#include <vector>

#include "core/result.h"
#include "scene/geometry.h"

namespace ff {

// Loads every triangle primitive reachable from the file's default scene (the first scene when none is
// marked default, every root node when there are no scenes, every mesh untransformed when there are no
// nodes), one Mesh per (node, primitive), in depth-first node order.
//  - Positions and normals are in the file's world space: node transforms (matrix or TRS) are composed
//    from the root; normals use the inverse transpose and are normalized. Skinned meshes keep the bind
//    pose (node transforms only); morph targets are ignored.
//  - Triangles are counter-clockwise in world space: primitives under a mirroring transform
//    (negative determinant) have their winding reversed, as the spec prescribes.
//  - TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN are loaded; POINTS and LINE* primitives are skipped.
//    Triangles that repeat a vertex index (strip stitching) are dropped.
//  - A primitive without NORMAL gets flat normals: three unshared vertices per triangle.
//  - Mesh::color = the material's baseColorFactor rgb (Mesh's default when there is no material).
//  - Only vertices referenced by the primitive's triangles are kept, so bounds_of() is tight.
// Every accessor range is checked against its buffer view and buffer before it is read. Errors are one
// line, "<path>: <field>: <problem>", e.g. "fox.glb: meshes: no triangle primitives". Prints nothing;
// images are neither decoded nor required.
Result<std::vector<Mesh>> load_gltf(const std::filesystem::path& path);

}  // namespace ff
