#include "scene/scene_geometry.h"

#include <cmath>

#include "scene/generators.h"
#include "scene/gltf_loader.h"
#include "scene/hair_file.h"
#include "scene/shapes.h"
#include "scene/tfx_file.h"

namespace ff {

size_t SceneGeometry::triangle_count() const {
    size_t n = 0;
    for (auto& m : meshes) n += m.triangle_count();
    return n;
}

static std::string lower_ext(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

static Result<StrandSet> load_strand_file(const std::filesystem::path& path) {
    std::string ext = lower_ext(path);
    if (ext == ".hair") {
        FF_TRY(file, read_hair_file(path));
        return std::move(file.strands);
    }
    if (ext == ".tfx") return read_tfx_file(path);
    return fail(path.filename().string() + ": file: unknown strand format '" + ext + "' (expected .hair or .tfx)");
}

// A generator's error prefixed with the entry it came from.
static Result<StrandSet> named(const std::string& name, Result<StrandSet> r) {
    if (!r) return fail(name + ": " + r.error().message);
    return r;
}

Result<SceneGeometry> load_geometry(const Scene& scene, const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    SceneGeometry g;
    g.source = scene.source.empty() ? "built-in scene" : scene.source.filename().string();
    std::vector<size_t> entry_first(scene.meshes.size() + 1, 0);  // entry i made meshes [first[i], first[i+1])
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        entry_first[i] = g.meshes.size();
        const MeshDesc& d = scene.meshes[i];
        std::vector<Mesh> loaded;
        if (d.kind == ShapeKind::file) {
            say("loading " + d.file.filename().string());
            FF_TRY(meshes, load_gltf(d.file));
            loaded = std::move(meshes);
        } else if (d.kind == ShapeKind::plane) {
            loaded.push_back(make_plane(d.plane_size));
        } else {
            loaded.push_back(make_sphere(d.sphere_radius, d.sphere_subdivisions));
        }
        for (Mesh& m : loaded) {
            apply_placement(m, d.placement.scale, d.placement.translate);
            if (d.color) m.color = *d.color;
            g.bounds.grow(bounds_of(m));
            g.meshes.push_back(std::move(m));
        }
    }
    entry_first[scene.meshes.size()] = g.meshes.size();
    // Generators that grow on a mesh name a scene mesh entry; a glTF entry may have produced several
    // meshes (one per primitive), which are merged for growing.
    auto entry_mesh = [&](uint32_t entry) {
        Mesh merged;
        for (size_t i = entry_first[entry]; i < entry_first[entry + 1]; ++i) {
            const Mesh& m = g.meshes[i];
            auto base = uint32_t(merged.positions.size());
            merged.positions.insert(merged.positions.end(), m.positions.begin(), m.positions.end());
            merged.normals.insert(merged.normals.end(), m.normals.begin(), m.normals.end());
            for (uint32_t idx : m.indices) merged.indices.push_back(base + idx);
        }
        return merged;
    };

    for (size_t h = 0; h < scene.hair.size(); ++h) {
        const HairDesc& d = scene.hair[h];
        StrandSet s;
        std::string name;
        switch (d.kind) {
            case HairSourceKind::file: {
                name = "hair[" + std::to_string(h) + "] (" + d.file.filename().string() + ")";
                say("loading " + d.file.filename().string());
                FF_TRY(file, load_strand_file(d.file));
                s = std::move(file);
                apply_placement(s, d.placement.scale, d.placement.translate);
                break;
            }
            case HairSourceKind::scalp: {
                name = "hair[" + std::to_string(h) + "] (scalp)";
                say("growing " + name);
                Mesh on;
                if (d.scalp.mesh) on = entry_mesh(*d.scalp.mesh);
                FF_TRY(grown, named(g.source + ": " + name, generate_scalp(d.scalp, d.seed, d.scalp.mesh ? &on : nullptr)));
                s = std::move(grown);
                break;
            }
            case HairSourceKind::fur: {
                name = "hair[" + std::to_string(h) + "] (fur)";
                say("growing " + name);
                FF_TRY(grown, named(g.source + ": " + name, generate_fur(d.fur, d.seed, entry_mesh(d.fur.mesh))));
                s = std::move(grown);
                break;
            }
            case HairSourceKind::grass: {
                name = "hair[" + std::to_string(h) + "] (grass)";
                say("growing " + name);
                FF_TRY(grown, named(g.source + ": " + name, generate_grass(d.grass, d.seed)));
                s = std::move(grown);
                break;
            }
        }
        auto ok = validate(s, g.source + ": " + name);
        if (!ok) return std::unexpected(ok.error());
        size_t n = s.point_count();
        if (d.thickness || s.thickness.size() != n) s.thickness.assign(n, d.thickness.value_or(default_hair_thickness));
        if (d.diffuse || s.color.size() != n) s.color.assign(n, d.diffuse.value_or(default_hair_color));
        if (d.transparency || s.transparency.size() != n) s.transparency.assign(n, d.transparency.value_or(0.0f));
        for (auto& p : s.points) g.bounds.grow(p);
        g.strand_material.insert(g.strand_material.end(), s.strand_count(), uint32_t(g.materials.size()));
        g.materials.push_back({d.ambient, d.specular, d.shininess, float(d.shift_deg * M_PI / 180.0)});
        g.hair_names.push_back(name);
        append(g.strands, s);
    }
    return g;
}

}  // namespace ff
