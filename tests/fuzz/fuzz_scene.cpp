// Scene files: parse_scene_json on arbitrary text as "<tmp>/fuzz.json" and, when it parses and asks for little
// work, load_geometry. The temporary folder holds small valid files for references to resolve to: a.hair,
// b.tfx, c.gltf (with c.bin) and d.glb. A scene that refers to any other file, or whose generators, spheres or
// entries would take long to build even though they are valid, is parsed only.
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "scene/scene.h"
#include "scene/scene_geometry.h"

namespace {

namespace fs = ff_fuzz::fs;

fs::path dir;
fs::path scene_path;
std::vector<fs::path> hair_files, mesh_files;

// Work bounds for load_geometry: points generated, sphere triangles, entries.
constexpr uint64_t max_points_per_entry = 20000;
constexpr uint64_t max_points = 50000;
constexpr uint64_t max_sphere_triangles = 50000;
constexpr size_t max_entries = 32;

bool listed(const std::vector<fs::path>& files, const fs::path& p) {
    for (const fs::path& f : files)
        if (f == p) return true;
    return false;
}

bool cheap_enough(const ff::Scene& s) {
    if (s.meshes.size() > max_entries || s.hair.size() > max_entries) return false;
    uint64_t triangles = 0;
    for (const ff::MeshDesc& m : s.meshes) {
        if (m.kind == ff::ShapeKind::file && !listed(mesh_files, m.file)) return false;
        if (m.kind == ff::ShapeKind::sphere) {
            const uint64_t b = m.sphere_subdivisions;
            triangles += 4 * b * b;
        }
    }
    if (triangles > max_sphere_triangles) return false;
    uint64_t points = 0;
    for (const ff::HairDesc& h : s.hair) {
        uint64_t n = 0;
        switch (h.kind) {
            case ff::HairSourceKind::file:
                if (!listed(hair_files, h.file)) return false;
                break;
            case ff::HairSourceKind::scalp: n = uint64_t(h.scalp.count) * (uint64_t(h.scalp.segments) + 1); break;
            case ff::HairSourceKind::fur: n = uint64_t(h.fur.count) * (uint64_t(h.fur.segments) + 1); break;
            case ff::HairSourceKind::grass: n = uint64_t(h.grass.count) * (uint64_t(h.grass.segments) + 1); break;
        }
        if (n > max_points_per_entry) return false;
        points += n;
    }
    return points <= max_points;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    dir = ff_fuzz::private_dir("fuzz_scene");
    scene_path = dir / "fuzz.json";
    ff_fuzz::write_file(dir / "a.hair", ff_fuzz::tiny_hair());
    ff_fuzz::write_file(dir / "b.tfx", ff_fuzz::tiny_tfx());
    ff_fuzz::write_file(dir / "c.bin", ff_fuzz::triangle_bin());
    ff_fuzz::write_file(dir / "c.gltf", ff_fuzz::triangle_gltf("c.bin"));
    ff_fuzz::write_file(dir / "d.glb", ff_fuzz::triangle_glb());
    hair_files = {dir / "a.hair", dir / "b.tfx"};
    mesh_files = {dir / "c.gltf", dir / "d.glb"};
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto parsed = ff::parse_scene_json(text, scene_path);
    if (!ff_fuzz::accepted(parsed)) return 0;
    if (!cheap_enough(parsed->scene)) {
        if (ff_fuzz::verbose()) std::fprintf(stderr, "  -> geometry not loaded (too much work or other files)\n");
        return 0;
    }
    auto geometry = ff::load_geometry(parsed->scene);
    if (ff_fuzz::verbose())
        std::fprintf(stderr, "  -> geometry: %s\n", geometry ? "loaded" : geometry.error().message.c_str());
    if (!geometry) {
        ff_fuzz::check_message(geometry.error());
    } else {
        const ff::SceneGeometry& g = *geometry;
        if (g.strand_material.size() != g.strands.strand_count()) __builtin_trap();
        if (g.materials.size() != parsed->scene.hair.size()) __builtin_trap();
        const size_t n = g.strands.point_count();
        if (g.strands.thickness.size() != n || g.strands.color.size() != n || g.strands.transparency.size() != n)
            __builtin_trap();
    }
    return 0;
}
