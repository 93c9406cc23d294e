// A scene with its geometry loaded: meshes and strands in world space, strand attributes resolved
// per point (thickness, Kd, opacity), one material per hair entry.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scene/geometry.h"
#include "scene/scene.h"

namespace ff {

struct HairMaterial {
    glm::vec3 ambient{0.03f};
    glm::vec3 specular{0.3f};
    float shininess = 40.0f;
    float shift_rad = 0.0f;
};

// Used where neither the scene nor the file gives a thickness (TressFX files, generators).
inline constexpr float default_hair_thickness = 0.0008f;
inline constexpr glm::vec3 default_hair_color{0.30f, 0.20f, 0.12f};

struct SceneGeometry {
    std::vector<Mesh> meshes;
    StrandSet strands;                     // thickness, color and transparency filled for every point
    std::vector<uint32_t> strand_material;  // per strand: index into materials
    std::vector<HairMaterial> materials;    // one per Scene::hair entry
    std::vector<std::string> hair_names;    // one per Scene::hair entry, for messages: "hair[0] (grass)"
    std::string source;                     // the scene file's name, for messages ("built-in scene" if none)
    Bounds bounds;                          // meshes and strands
    size_t triangle_count() const;
};

// Loads every mesh and hair entry of the scene. `progress` (may be empty) gets one line per entry.
Result<SceneGeometry> load_geometry(const Scene& scene, const std::function<void(const std::string&)>& progress = {});

}  // namespace ff
