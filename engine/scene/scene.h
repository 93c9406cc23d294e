// The scene description: what a scene file (JSON) says, before any geometry is loaded.
// Conventions (README "Conventions"): right-handed, Y up, world units are the scene's own;
// placement world = local * scale + translate; paths are relative to the scene file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/animation.h"

namespace ff {

struct CameraDesc {
    glm::vec3 eye{0.0f, 1.0f, 4.0f};
    glm::vec3 target{0.0f, 1.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y_deg = 40.0f;  // full vertical field of view
    uint32_t width = 640;
    uint32_t height = 480;
};

enum class LightType { directional, spot };

struct LightDesc {
    LightType type = LightType::directional;
    glm::vec3 position{0.0f};               // spot only
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // the direction the light travels (normalized on load)
    float cone_deg = 30.0f;                  // spot: half angle, hard edge
    glm::vec3 color{1.0f};
    float intensity = 1.0f;                  // L = color * intensity, no falloff
    std::vector<LightKey> keys;              // animation (scene/animation.h), sorted by frame
};

struct Placement {
    float scale = 1.0f;  // uniform
    glm::vec3 translate{0.0f};
};

// A mesh entry: a glTF file or a built-in shape.
enum class ShapeKind { file, plane, sphere };
struct MeshDesc {
    ShapeKind kind = ShapeKind::file;
    std::filesystem::path file;         // resolved against the scene file's folder
    std::optional<glm::vec3> color;     // overrides the file's baseColorFactor
    Placement placement;
    glm::vec2 plane_size{10.0f, 10.0f};  // plane: in the local XZ plane, centred, normal +Y
    float sphere_radius = 1.0f;          // sphere: centred at the local origin
    uint32_t sphere_subdivisions = 48;   // sphere: latitude bands (longitude = 2x)
};

// Built-in strand generators (engine/scene/generators.h).
enum class HairSourceKind { file, scalp, fur, grass };

// The most points (count x (segments + 1)) that one generator entry, and all of a scene's generator entries
// together, may ask for: 2^25 points is about 1 GiB of CPU memory with their attributes and 512 MiB on the GPU,
// ten times a dense groom. Checked by the scene parser (naming the field) and again by the generators.
constexpr uint64_t max_generated_points = uint64_t{1} << 25;
// Lights a scene may have: the frame constants hold this many (FF_MAX_LIGHTS in ff_shared.h; renderer.cpp
// asserts that the two agree).
constexpr size_t max_lights = 8;

struct ScalpParams {          // hair growing from a sphere's upper part, or from a mesh's surface
    uint32_t count = 10000;
    uint32_t segments = 16;
    float length = 0.6f;
    float curl = 0.0f;        // amplitude of a helical curl, world units
    float curl_period = 0.1f; // world units of length per turn
    float wave = 0.0f;        // amplitude of a planar wave, world units
    float fall = 0.6f;        // 0 = straight out along the normal, 1 = hangs down (gravity-like)
    glm::vec3 sphere_center{0.0f, 1.5f, 0.0f};
    float sphere_radius = 0.3f;
    float coverage_deg = 110.0f;  // roots within this angle of +Y on the sphere
    std::optional<uint32_t> mesh; // index into Scene::meshes: grow on that mesh instead of the sphere
};

struct FurParams {            // fur on a glTF mesh (area-weighted roots, along the normal with bend)
    uint32_t mesh = 0;        // index into Scene::meshes
    uint32_t count = 20000;
    uint32_t segments = 4;
    float length = 0.05f;
    float bend = 0.3f;        // 0 = straight along the normal, 1 = lies down along gravity
};

struct GrassParams {          // Reeves & Blau style blades on a ground patch in the XZ plane
    uint32_t count = 20000;
    uint32_t segments = 6;
    glm::vec2 size{4.0f, 4.0f};
    glm::vec3 center{0.0f};
    float height = 0.25f;
    float height_jitter = 0.4f;  // relative
    float bend = 0.4f;
};

struct HairDesc {
    HairSourceKind kind = HairSourceKind::file;
    std::filesystem::path file;           // .hair or .tfx
    uint32_t seed = 1;
    ScalpParams scalp;
    FurParams fur;
    GrassParams grass;
    Placement placement;                  // applied to file strands only (generators work in world space)
    std::optional<float> thickness;       // diameter, world units, not scaled; overrides the file's
    std::optional<glm::vec3> diffuse;     // Kd; overrides per-point colour from the file
    glm::vec3 specular{0.3f};             // Ks
    float shininess = 40.0f;              // n
    float shift_deg = 0.0f;               // psi
    glm::vec3 ambient{0.03f};             // Ka (added as is: not multiplied by the scene ambient)
    std::optional<float> transparency;    // overrides per-point transparency from the file
};

struct Scene {
    std::filesystem::path source;  // the scene file, empty for the built-in default scene
    CameraDesc camera;
    std::vector<CameraKey> camera_keys;  // animation (scene/animation.h): keyframes sorted by frame,
    std::optional<Turntable> turntable;  // or a turntable, or neither
    glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
    glm::vec3 ambient{0.05f};
    std::vector<LightDesc> lights;
    std::vector<MeshDesc> meshes;
    std::vector<HairDesc> hair;
};

// Parses a scene file. Errors name the file and the JSON path of the field ("scene.json: lights[1].cone_deg:
// expected a number in (0, 90)"). Unknown keys produce warnings (returned, not printed).
struct SceneParse {
    Scene scene;
    std::vector<std::string> warnings;
};
Result<SceneParse> load_scene_file(const std::filesystem::path& path);
Result<SceneParse> parse_scene_json(const std::string& text, const std::filesystem::path& path_for_messages);

// The built-in default scene (a head of hair over a ground plane with a spot light).
Scene default_scene();

}  // namespace ff
