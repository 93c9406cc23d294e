// filiform-export: loads a scene exactly as filiform-render does (scene file -> Scene -> SceneGeometry:
// generators, glTF meshes, hair files, placement, per-point attributes) and writes what the brute-force
// reference (`--method raytrace`) traces, at full detail (no level of detail), to one file that other
// renderers (tools/mitsuba_check.py) can read without the engine.
//
// File layout (all little-endian):
//   bytes 0..7    magic "FFEXPORT"
//   bytes 8..15   uint64 H: length of the JSON header in bytes
//   bytes 16..    the JSON header (UTF-8, H bytes), then zero padding to a multiple of 16
//   then          the arrays, each starting at a multiple of 16 bytes from the file's start
// The header holds the camera, background, ambient, lights (direction normalized, radiance = color *
// intensity), one entry per mesh (name, albedo, vertex and triangle ranges) and per hair material, and
// "arrays": name -> {"dtype": "<f4" | "<u4", "shape": [...], "offset": bytes from the file's start}.
// Arrays (V vertices, T triangles, S strands, P strand points):
//   mesh_positions   <f4 [V, 3]  world space, meshes concatenated in scene order
//   mesh_normals     <f4 [V, 3]  per vertex (flat where a primitive has none)
//   mesh_indices     <u4 [T, 3]  into mesh_positions (global)
//   strand_first     <u4 [S + 1] strand s owns points [strand_first[s], strand_first[s + 1]), root first
//   strand_points    <f4 [P, 3]  world space
//   strand_thickness <f4 [P]     diameter, world units
//   strand_color     <f4 [P, 3]  Kd, linear RGB
//   strand_opacity   <f4 [P]     1 - transparency
//   strand_material  <u4 [S]     index into hair_materials
// The file is written to a temporary name in the destination folder and renamed into place.
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "scene/animation.h"
#include "scene/scene_geometry.h"

using namespace ff;
namespace fs = std::filesystem;

static const char* usage =
    "usage: filiform-export SCENE.json OUT [--width W --height H] [-q]\n"
    "  Writes the scene's full-detail geometry, materials, lights and camera (what the reference\n"
    "  renderer traces) to OUT: magic \"FFEXPORT\", uint64 header length, JSON header, raw\n"
    "  little-endian arrays (see apps/export_main.cpp).\n";

namespace {

std::string json_string(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
            o += buf;
        } else {
            o += c;
        }
    }
    return o + "\"";
}

// Shortest text that reads back as the same float.
std::string num(float v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}

// Built by appending ("[" + std::string trips a GCC 12 -Wrestrict false positive).
std::string list(std::initializer_list<float> values) {
    std::string s(1, '[');
    for (float v : values) {
        if (s.size() > 1) s += ", ";
        s += num(v);
    }
    s += ']';
    return s;
}
std::string vec(const glm::vec3& v) { return list({v.x, v.y, v.z}); }
std::string vec(const glm::vec4& v) { return list({v.x, v.y, v.z, v.w}); }

struct Array {
    std::string name, dtype;
    std::vector<uint64_t> shape;
    std::vector<uint8_t> bytes;
};

template <class T>
Array make_array(const std::string& name, const char* dtype, std::vector<uint64_t> shape, const std::vector<T>& data) {
    Array a{name, dtype, std::move(shape), {}};
    a.bytes.resize(data.size() * sizeof(T));
    if (!data.empty()) std::memcpy(a.bytes.data(), data.data(), a.bytes.size());
    return a;
}

std::vector<float> flatten(const std::vector<glm::vec3>& v) {
    std::vector<float> f(v.size() * 3);
    for (size_t i = 0; i < v.size(); ++i) {
        f[3 * i] = v[i].x;
        f[3 * i + 1] = v[i].y;
        f[3 * i + 2] = v[i].z;
    }
    return f;
}

uint64_t align16(uint64_t v) { return (v + 15) / 16 * 16; }

Result<void> write_export(const fs::path& path, const Scene& scene, const SceneGeometry& g) {
    static_assert(std::endian::native == std::endian::little, "the export format is little-endian");
    // Meshes, concatenated.
    std::vector<glm::vec3> pos, nrm;
    std::vector<uint32_t> idx;
    std::ostringstream meshes;
    for (size_t m = 0; m < g.meshes.size(); ++m) {
        const Mesh& mesh = g.meshes[m];
        const uint32_t v0 = uint32_t(pos.size()), t0 = uint32_t(idx.size() / 3);
        if (mesh.normals.size() != mesh.positions.size())
            return fail(path.string() + ": mesh " + std::to_string(m) + " has " + std::to_string(mesh.normals.size()) +
                        " normals for " + std::to_string(mesh.positions.size()) + " vertices");
        pos.insert(pos.end(), mesh.positions.begin(), mesh.positions.end());
        nrm.insert(nrm.end(), mesh.normals.begin(), mesh.normals.end());
        for (uint32_t i : mesh.indices) idx.push_back(v0 + i);
        meshes << (m ? ",\n    " : "\n    ") << "{\"name\": " << json_string(mesh.name) << ", \"albedo\": " << vec(mesh.color)
               << ", \"first_vertex\": " << v0 << ", \"vertex_count\": " << mesh.positions.size()
               << ", \"first_triangle\": " << t0 << ", \"triangle_count\": " << mesh.triangle_count() << "}";
    }
    const StrandSet& st = g.strands;
    const size_t np = st.point_count();
    if (st.thickness.size() != np || st.color.size() != np || st.transparency.size() != np)
        return fail(path.string() + ": strand attributes are not resolved per point");
    std::vector<float> opacity(np);
    for (size_t i = 0; i < np; ++i) opacity[i] = 1.0f - st.transparency[i];

    std::vector<Array> arrays;
    arrays.push_back(make_array("mesh_positions", "<f4", {pos.size(), 3}, flatten(pos)));
    arrays.push_back(make_array("mesh_normals", "<f4", {nrm.size(), 3}, flatten(nrm)));
    arrays.push_back(make_array("mesh_indices", "<u4", {idx.size() / 3, 3}, idx));
    arrays.push_back(make_array("strand_first", "<u4", {st.first.size()}, st.first));
    arrays.push_back(make_array("strand_points", "<f4", {np, 3}, flatten(st.points)));
    arrays.push_back(make_array("strand_thickness", "<f4", {np}, st.thickness));
    arrays.push_back(make_array("strand_color", "<f4", {np, 3}, flatten(st.color)));
    arrays.push_back(make_array("strand_opacity", "<f4", {np}, opacity));
    arrays.push_back(make_array("strand_material", "<u4", {g.strand_material.size()}, g.strand_material));

    std::ostringstream lights;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const LightDesc& l = scene.lights[i];
        const bool spot = l.type == LightType::spot;
        lights << (i ? ",\n    " : "\n    ") << "{\"type\": \"" << (spot ? "spot" : "directional") << "\", \"direction\": "
               << vec(glm::normalize(l.direction)) << ", \"radiance\": " << vec(l.color * l.intensity);
        if (spot)
            lights << ", \"position\": " << vec(l.position) << ", \"cone_deg\": " << num(l.cone_deg)
                   << ", \"cos_cone\": " << num(std::cos(glm::radians(l.cone_deg)));
        lights << "}";
    }
    std::ostringstream mats;
    for (size_t i = 0; i < g.materials.size(); ++i) {
        const HairMaterial& m = g.materials[i];
        mats << (i ? ",\n    " : "\n    ") << "{\"ambient\": " << vec(m.ambient) << ", \"specular\": " << vec(m.specular)
             << ", \"shininess\": " << num(m.shininess) << ", \"shift_rad\": " << num(m.shift_rad) << "}";
    }

    // The header's array offsets depend on the header's length: lay the arrays out after a header
    // whose offsets are printed at a fixed width, so the length does not change with their values.
    auto header_text = [&](uint64_t data_start) {
        std::ostringstream h;
        const CameraDesc& c = scene.camera;
        h << "{\n  \"format\": \"filiform-export\", \"version\": 1,\n  \"scene\": " << json_string(scene.source.string())
          << ",\n  \"camera\": {\"eye\": " << vec(c.eye) << ", \"target\": " << vec(c.target) << ", \"up\": " << vec(c.up)
          << ", \"fov_y\": " << num(c.fov_y_deg) << ", \"width\": " << c.width << ", \"height\": " << c.height << "},\n"
          << "  \"background\": " << vec(scene.background) << ",\n  \"ambient\": " << vec(scene.ambient) << ",\n"
          << "  \"lights\": [" << lights.str() << "],\n  \"meshes\": [" << meshes.str() << "],\n"
          << "  \"hair_materials\": [" << mats.str() << "],\n"
          << "  \"counts\": {\"strands\": " << st.strand_count() << ", \"points\": " << np << ", \"segments\": "
          << st.segment_count() << ", \"triangles\": " << idx.size() / 3 << "},\n  \"arrays\": {";
        uint64_t off = data_start;
        for (size_t i = 0; i < arrays.size(); ++i) {
            const Array& a = arrays[i];
            char buf[24];
            std::snprintf(buf, sizeof buf, "%20llu", static_cast<unsigned long long>(off));
            h << (i ? ",\n    " : "\n    ") << json_string(a.name) << ": {\"dtype\": \"" << a.dtype << "\", \"shape\": [";
            for (size_t k = 0; k < a.shape.size(); ++k) h << (k ? ", " : "") << a.shape[k];
            h << "], \"offset\": " << buf << "}";
            off = align16(off + a.bytes.size());
        }
        h << "}\n}\n";
        return h.str();
    };
    const uint64_t header_len = header_text(0).size();
    const uint64_t data_start = align16(16 + header_len);
    const std::string header = header_text(data_start);
    if (header.size() != header_len) return fail(path.string() + ": internal error: header length changed");

    std::error_code ec;
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(dir, ec)) return fail(path.string() + ": cannot write: the folder " + dir.string() + " does not exist");
    if (fs::is_directory(path, ec)) return fail(path.string() + ": cannot write: it is a folder");
    const fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
    struct Remove {
        fs::path p;
        bool keep = false;
        ~Remove() {
            std::error_code e;
            if (!keep) fs::remove(p, e);
        }
    } guard{tmp};
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) return fail(path.string() + ": cannot open " + tmp.string() + " for writing");
        f.write("FFEXPORT", 8);
        const uint64_t hl = header_len;
        f.write(reinterpret_cast<const char*>(&hl), 8);
        f.write(header.data(), std::streamsize(header.size()));
        uint64_t at = 16 + header_len;
        static const char zeros[16] = {};
        auto pad_to = [&](uint64_t target) {
            f.write(zeros, std::streamsize(target - at));
            at = target;
        };
        pad_to(data_start);
        for (const Array& a : arrays) {
            f.write(reinterpret_cast<const char*>(a.bytes.data()), std::streamsize(a.bytes.size()));
            at += a.bytes.size();
            pad_to(align16(at));
        }
        f.flush();
        if (!f) return fail(path.string() + ": write failed (disk full?)");
    }
    fs::rename(tmp, path, ec);
    if (ec) return fail(path.string() + ": cannot rename the temporary file into place: " + ec.message());
    guard.keep = true;
    return {};
}

bool parse_uint(const char* s, uint32_t& out) {
    if (!s || !*s || s[0] == '-') return false;
    char* end = nullptr;
    unsigned long v = std::strtoul(s, &end, 10);
    if (*end || v == 0 || v > 0xffffffffu) return false;
    out = uint32_t(v);
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> positional;
    std::optional<uint32_t> width, height;
    bool quiet = false;
    auto bad = [](const std::string& msg) {
        std::fprintf(stderr, "filiform-export: error: %s\n", msg.c_str());
        return 2;
    };
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            std::fputs(usage, stdout);
            return 0;
        } else if (a == "--width" || a == "--height") {
            uint32_t v;
            if (!parse_uint(i + 1 < argc ? argv[++i] : nullptr, v)) return bad(a + ": expects a positive integer");
            (a == "--width" ? width : height) = v;
        } else if (a == "-q" || a == "--quiet") {
            quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            return bad("unknown option '" + a + "' (see --help)");
        } else {
            positional.push_back(a);
        }
    }
    if (positional.size() != 2) return bad("expects SCENE.json and OUT (see --help)");
    auto error = [](const Error& e) {
        std::fprintf(stderr, "filiform-export: error: %s\n", e.message.c_str());
        return 1;
    };
    auto parsed = load_scene_file(positional[0]);
    if (!parsed) return error(parsed.error());
    for (auto& w : parsed->warnings) std::fprintf(stderr, "filiform-export: warning: %s\n", w.c_str());
    // An animated scene is exported at its first frame, as filiform-render renders it without --frame-range.
    Scene scene = scene_at_frame(parsed->scene, first_frame(parsed->scene));
    if (width) scene.camera.width = *width;
    if (height) scene.camera.height = *height;
    auto geometry = load_geometry(scene, [&](const std::string& s) {
        if (!quiet) std::fprintf(stderr, "  %s\n", s.c_str());
    });
    if (!geometry) return error(geometry.error());
    if (auto ok = write_export(positional[1], scene, *geometry); !ok) return error(ok.error());
    if (!quiet)
        std::fprintf(stderr, "wrote %s: %zu triangles, %zu strands, %zu segments\n", positional[1].c_str(),
                     geometry->triangle_count(), geometry->strands.strand_count(), geometry->strands.segment_count());
    return 0;
}
