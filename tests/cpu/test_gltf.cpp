// glTF loading (real files and hand-written edge cases) and the built-in shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "scene/gltf_loader.h"
#include "scene/shapes.h"
#include "test_support.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::data_dir;
using test::TempDir;

template <class T>
std::string bytes_of(const std::vector<T>& v) {
    std::string s(v.size() * sizeof(T), '\0');
    std::memcpy(s.data(), v.data(), s.size());
    return s;
}

size_t total_triangles(const std::vector<Mesh>& meshes) {
    size_t n = 0;
    for (const Mesh& m : meshes) n += m.triangle_count();
    return n;
}

Bounds total_bounds(const std::vector<Mesh>& meshes) {
    Bounds b;
    for (const Mesh& m : meshes) b.grow(bounds_of(m));
    return b;
}

// Structure every loaded mesh must have: finite positions, unit normals, indices in range.
void expect_well_formed(const std::vector<Mesh>& meshes) {
    for (const Mesh& m : meshes) {
        ASSERT_EQ(m.positions.size(), m.normals.size()) << m.name;
        ASSERT_EQ(m.indices.size() % 3, 0u) << m.name;
        for (const glm::vec3& p : m.positions)
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << m.name;
        for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f) << m.name;
        for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size()) << m.name;
    }
}

// Flat normals: unshared corners, and each corner's normal is the unit normal of its (CCW) triangle.
void expect_flat_normals(const Mesh& m) {
    ASSERT_EQ(m.positions.size(), m.indices.size()) << "flat shading must not share vertices";
    size_t checked = 0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 face = glm::cross(b - a, c - a);
        if (glm::length(face) < 1e-12f) continue;  // zero-area: any unit normal is acceptable
        const glm::vec3 f = glm::normalize(face);
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 n = m.normals[m.indices[t + k]];
            EXPECT_GT(glm::dot(n, f), 0.999f) << "triangle " << t / 3;
            EXPECT_LT(std::abs(glm::dot(n, glm::normalize(b - a))), 1e-3f);
            EXPECT_LT(std::abs(glm::dot(n, glm::normalize(c - a))), 1e-3f);
        }
        ++checked;
    }
    EXPECT_GT(checked, 0u);
}

TEST(GltfReal, FoxSkinnedGlb) {
    const fs::path p = data_dir() / "Fox.glb";
    FF_REQUIRE_FILE(p);
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    EXPECT_EQ(total_triangles(*meshes), 576u);
    expect_well_formed(*meshes);
    for (const Mesh& m : *meshes) expect_flat_normals(m);  // the fox has no NORMAL attribute
    EXPECT_FALSE(total_bounds(*meshes).empty());
}

TEST(GltfReal, SintelBustPositionsOnly) {
    const fs::path p = data_dir() / "sintel_bust.glb";
    FF_REQUIRE_FILE(p);
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    EXPECT_EQ(total_triangles(*meshes), 5952u);
    expect_well_formed(*meshes);
    ASSERT_EQ(meshes->size(), 1u);
    expect_flat_normals((*meshes)[0]);
    // baseColorFactor [0.8, 0.62, 0.52, 1]
    EXPECT_NEAR((*meshes)[0].color.r, 0.8f, 1e-6f);
    EXPECT_NEAR((*meshes)[0].color.g, 0.62f, 1e-6f);
    EXPECT_NEAR((*meshes)[0].color.b, 0.52f, 1e-6f);
}

TEST(GltfReal, TeapotEmbeddedBuffer) {
    const fs::path p = data_dir() / "teapot.gltf";
    FF_REQUIRE_FILE(p);
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    EXPECT_EQ(total_triangles(*meshes), 9128u);
    expect_well_formed(*meshes);
    // The node scales by 10; the accessor's max.y is 1.428, so the world top is ~14.28.
    const Bounds b = total_bounds(*meshes);
    EXPECT_NEAR(b.hi.y, 14.2828f, 1e-3f);
    EXPECT_NEAR(b.lo.z, -20.0f, 1e-3f);
    // Smooth normals from the file: vertices are shared.
    EXPECT_LT((*meshes)[0].positions.size(), (*meshes)[0].indices.size());
}

// One triangle (0,0,0) (1,0,0) (0,1,0) in a 36-byte external buffer, facing +Z; `nodes`, `scenes` and
// `primitive_extra` are spliced into the JSON.
const char* const kOneScene = R"("scene": 0, "scenes": [{"nodes": [0]}],)";
std::string triangle_gltf(const std::string& nodes, const std::string& scenes = kOneScene,
                          const std::string& primitive_extra = "") {
    return R"({"asset": {"version": "2.0"}, )" + scenes + R"(
      "nodes": )" + nodes + R"(,
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0})" + primitive_extra + R"(}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "buffers": [{"uri": "tri.bin", "byteLength": 36}]})";
}

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

TEST(GltfSynthetic, NodeTransformsCompose) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    // World = parent (scale 2) * child (translate 5, 0, 0): x in [10, 12], y in [0, 2].
    auto p = dir.write("t.gltf", triangle_gltf(R"([{"scale": [2, 2, 2], "children": [1]},
                                                    {"translation": [5, 0, 0], "mesh": 0}])"));
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    ASSERT_EQ(meshes->size(), 1u);
    const Bounds b = bounds_of((*meshes)[0]);
    EXPECT_FLOAT_EQ(b.lo.x, 10.0f);
    EXPECT_FLOAT_EQ(b.hi.x, 12.0f);
    EXPECT_FLOAT_EQ(b.hi.y, 2.0f);
    expect_flat_normals((*meshes)[0]);
    EXPECT_GT((*meshes)[0].normals[0].z, 0.999f);
}

TEST(GltfSynthetic, MatrixAndRotation) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    // Column-major matrix translating by (0, 0, 3), then a child rotated 90 degrees about +Y (x -> -z).
    auto p = dir.write("t.gltf", triangle_gltf(R"([{"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,3,1], "children": [1]},
                                                    {"rotation": [0, 0.7071068, 0, 0.7071068], "mesh": 0}])"));
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    const Bounds b = bounds_of((*meshes)[0]);
    EXPECT_NEAR(b.lo.z, 2.0f, 1e-5f);
    EXPECT_NEAR(b.hi.z, 3.0f, 1e-5f);
    EXPECT_NEAR(b.hi.x, 0.0f, 1e-5f);
    EXPECT_NEAR((*meshes)[0].normals[0].x, 1.0f, 1e-5f);  // +Z rotated about +Y is +X
}

TEST(GltfSynthetic, MirroredNodeKeepsOutwardWinding) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    auto p = dir.write("t.gltf", triangle_gltf(R"([{"scale": [-1, 1, 1], "mesh": 0}])"));
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    expect_flat_normals((*meshes)[0]);
    // Mirroring X keeps the +Z facing (inverse transpose of diag(-1, 1, 1)); the winding was reversed to match.
    EXPECT_GT((*meshes)[0].normals[0].z, 0.999f);
}

TEST(GltfSynthetic, NoSceneUsesRootNodes) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    auto p = dir.write("t.gltf", triangle_gltf(R"([{"translation": [0, 7, 0], "children": [1]},
                                                    {"mesh": 0}, {"mesh": 0}])", ""));
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    ASSERT_EQ(meshes->size(), 2u);  // node 1 under the translated root, node 2 a root of its own
    EXPECT_FLOAT_EQ(bounds_of((*meshes)[0]).lo.y, 7.0f);
    EXPECT_FLOAT_EQ(bounds_of((*meshes)[1]).lo.y, 0.0f);
}

// Interleaved position + normal (stride 24) for a unit quad in the XY plane, plus 8-bit indices.
TEST(GltfSynthetic, InterleavedStripFanAndLines) {
    TempDir dir;
    std::vector<float> vtx = {0, 0, 0, 0, 0, 2,  1, 0, 0, 0, 0, 2,  0, 1, 0, 0, 0, 2,  1, 1, 0, 0, 0, 2};
    std::string bin = bytes_of(vtx);           // 96 bytes
    bin += std::string("\x00\x01\x02\x03", 4);  // strip indices at 96
    bin += std::string("\x00\x01\x03\x02", 4);  // fan indices at 100
    dir.write("q.bin", bin);
    auto p = dir.write("q.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 1]}}],
      "meshes": [{"name": "quad", "primitives": [
          {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "mode": 5, "material": 0},
          {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 3, "mode": 6},
          {"attributes": {"POSITION": 0}, "indices": 2, "mode": 1},
          {"attributes": {"POSITION": 0}, "mode": 0}]}],
      "accessors": [
          {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
          {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 4, "type": "VEC3"},
          {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
          {"bufferView": 1, "byteOffset": 4, "componentType": 5121, "count": 4, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 96, "byteStride": 24},
                      {"buffer": 0, "byteOffset": 96, "byteLength": 8}],
      "buffers": [{"uri": "q.bin", "byteLength": 104}]})");
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    ASSERT_EQ(meshes->size(), 2u);  // lines and points skipped
    expect_well_formed(*meshes);
    for (const Mesh& m : *meshes) {
        EXPECT_EQ(m.triangle_count(), 2u) << m.name;
        EXPECT_EQ(m.positions.size(), 4u);
        for (const glm::vec3& n : m.normals) EXPECT_FLOAT_EQ(n.z, 1.0f);  // (0, 0, 2) normalized
        for (size_t t = 0; t < m.indices.size(); t += 3) {                 // both counter-clockwise from +Z
            const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                            c = m.positions[m.indices[t + 2]];
            EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << m.name << " triangle " << t / 3;
        }
    }
    EXPECT_EQ((*meshes)[0].name, "quad/0");
    EXPECT_FLOAT_EQ((*meshes)[0].color.g, 0.5f);
    EXPECT_EQ((*meshes)[1].color, Mesh{}.color);  // no material: Mesh's default
}

TEST(GltfSynthetic, SparsePositionsWithoutBufferView) {
    TempDir dir;
    // Zero-initialized positions with vertices 1 and 2 replaced sparsely: the unit triangle again.
    std::vector<uint16_t> idx = {1, 2};
    std::vector<float> vals = {1, 0, 0, 0, 1, 0};
    dir.write("s.bin", bytes_of(idx) + bytes_of(vals));
    auto p = dir.write("s.gltf", R"({"asset": {"version": "2.0"}, "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "accessors": [{"componentType": 5126, "count": 3, "type": "VEC3",
          "sparse": {"count": 2, "indices": {"bufferView": 0, "componentType": 5123},
                     "values": {"bufferView": 1}}}],
      "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 24}],
      "buffers": [{"uri": "s.bin", "byteLength": 28}]})");
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    const Bounds b = bounds_of((*meshes)[0]);
    EXPECT_EQ(b.lo, glm::vec3(0.0f));
    EXPECT_EQ(b.hi, glm::vec3(1.0f, 1.0f, 0.0f));
}

// Errors: one line naming the file and the field, never a crash.
void expect_error(const Result<std::vector<Mesh>>& r, const fs::path& file, const std::string& field) {
    ASSERT_FALSE(r) << "expected an error mentioning " << field;
    const std::string& msg = r.error().message;
    EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(GltfErrors, MissingFile) {
    TempDir dir;
    expect_error(load_gltf(dir.path() / "nope.glb"), "nope.glb", "file");
}

TEST(GltfErrors, EmptyFileAndDirectory) {
    TempDir dir;
    expect_error(load_gltf(dir.write("empty.gltf", "")), "empty.gltf", "file");
    fs::create_directories(dir.path() / "d.gltf");
    expect_error(load_gltf(dir.path() / "d.gltf"), "d.gltf", "file");
}

TEST(GltfErrors, MalformedJson) {
    TempDir dir;
    auto p = dir.write("bad.gltf", R"({"asset": {"version": "2.0"}, "nodes": [ {"mesh": 0 ]})");
    expect_error(load_gltf(p), p, "json");
}

TEST(GltfErrors, GlbWithoutMagic) {
    TempDir dir;
    auto p = dir.write("bad.glb", "this is not a binary gltf");
    expect_error(load_gltf(p), p, "header");
}

TEST(GltfErrors, TruncatedGlb) {
    TempDir dir;
    auto p = dir.write("trunc.glb", std::string("glTF\x02\x00\x00\x00\xff\x00\x00\x00", 12));
    expect_error(load_gltf(p), p, "gltf");
}

TEST(GltfErrors, AccessorPastBufferEnd) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    std::string text = triangle_gltf(R"([{"mesh": 0}])");
    text.replace(text.find(R"("count": 3)"), 10, R"("count": 4)");  // 48 bytes from a 36-byte view
    auto p = dir.write("past.gltf", text);
    expect_error(load_gltf(p), p, "accessors[0]");
}

TEST(GltfErrors, AccessorOffsetPastView) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    std::string text = triangle_gltf(R"([{"mesh": 0}])");
    text.replace(text.find(R"("bufferView": 0,)"), 16, R"("bufferView": 0, "byteOffset": 4,)");
    auto p = dir.write("off.gltf", text);
    expect_error(load_gltf(p), p, "accessors[0]");
}

TEST(GltfErrors, BufferViewPastBuffer) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    std::string text = triangle_gltf(R"([{"mesh": 0}])");
    text.replace(text.find(R"("buffer": 0,)"), 12, R"("buffer": 0, "byteOffset": 24,)");
    auto p = dir.write("view.gltf", text);
    auto r = load_gltf(p);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("view.gltf"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("bufferView"), std::string::npos) << r.error().message;
}

TEST(GltfErrors, IndexOutOfRange) {
    TempDir dir;
    std::vector<uint32_t> idx = {0, 1, 3};
    dir.write("tri.bin", bytes_of(kTriangle) + bytes_of(idx));
    auto p = dir.write("idx.gltf", R"({"asset": {"version": "2.0"}, "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
      "buffers": [{"uri": "tri.bin", "byteLength": 48}]})");
    expect_error(load_gltf(p), p, "meshes[0].primitives[0].indices");
}

TEST(GltfErrors, NoTrianglePrimitives) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    auto p = dir.write("lines.gltf", triangle_gltf(R"([{"mesh": 0}])", "", R"(, "mode": 1)"));
    expect_error(load_gltf(p), p, "meshes: no triangle primitives");
}

TEST(GltfErrors, NonFinitePosition) {
    TempDir dir;
    std::vector<float> tri = kTriangle;
    tri[4] = std::nanf("");
    dir.write("tri.bin", bytes_of(tri));
    auto p = dir.write("nan.gltf", triangle_gltf(R"([{"mesh": 0}])"));
    expect_error(load_gltf(p), p, "non-finite");
}

TEST(GltfErrors, NodeCycleAndBadReferences) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    auto cyc = dir.write("cycle.gltf", triangle_gltf(R"([{"mesh": 0, "children": [1]}, {"children": [0]}])"));
    expect_error(load_gltf(cyc), cyc, "nodes[0]");
    auto child = dir.write("child.gltf", triangle_gltf(R"([{"mesh": 0, "children": [5]}])"));
    expect_error(load_gltf(child), child, "nodes[0].children");
    auto mesh = dir.write("mesh.gltf", triangle_gltf(R"([{"mesh": 3}])"));
    expect_error(load_gltf(mesh), mesh, "nodes[0].mesh");
    std::string vec2 = triangle_gltf(R"([{"mesh": 0}])");
    vec2.replace(vec2.find(R"("VEC3")"), 6, R"("VEC2")");
    auto type = dir.write("type.gltf", vec2);
    expect_error(load_gltf(type), type, "accessors[0].type");
}

// ---- built-in shapes -------------------------------------------------------------------------------

// --- hostile input (issue 14): every case is an error, quickly, with no large allocation ---

// The triangle file with its accessor's JSON replaced.
std::string with_accessor(const std::string& accessor) {
    std::string text = triangle_gltf(R"([{"mesh": 0}])");
    const std::string old = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"})";
    return text.replace(text.find(old), old.size(), accessor);
}

TEST(GltfErrors, HugeAccessorCountIsCheckedBeforeAllocating) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    // Over the element limit, and within it but far past the 36-byte view: both refused before allocating.
    for (const char* count : {"268435456", "67108864", "1000000"}) {
        auto p = dir.write("huge.gltf", with_accessor(R"({"bufferView": 0, "componentType": 5126, "count": )" +
                                                      std::string(count) + R"(, "type": "VEC3"})"));
        expect_error(load_gltf(p), p, "accessors[0]");
    }
    // No buffer view: zeros that no byte in the file pays for, so the limit is lower.
    for (const char* count : {"268435456", "16777216"}) {
        auto p = dir.write("zeros.gltf", with_accessor(R"({"componentType": 5126, "count": )" + std::string(count) +
                                                       R"(, "type": "VEC3"})"));
        auto r = load_gltf(p);
        expect_error(r, p, "accessors[0].count");
        if (!r) {
            EXPECT_NE(r.error().message.find("without a buffer view"), std::string::npos) << r.error().message;
        }
    }
}

TEST(GltfErrors, AccessorReusedManyTimesHitsTheDecodeBudget) {
    // 4096 nodes drawing one mesh whose accessor has 2^20 zero elements: 12G values, refused early.
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    std::string nodes = "[";
    for (int i = 0; i < 4096; ++i) nodes += i ? R"(,{"mesh": 0})" : R"({"mesh": 0})";
    nodes += "]";
    std::string roots = R"("scene": 0, "scenes": [{"nodes": [)";
    for (int i = 0; i < 4096; ++i) {
        if (i) roots += ',';
        roots += std::to_string(i);
    }
    roots += "]}],";
    std::string text = triangle_gltf(nodes, roots);
    const std::string old = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"})";
    text.replace(text.find(old), old.size(), R"({"componentType": 5126, "count": 1048575, "type": "VEC3"})");
    auto p = dir.write("reused.gltf", text);
    auto r = load_gltf(p);
    ASSERT_FALSE(r);
    EXPECT_TRUE(r.error().message.find("values") != std::string::npos ||
                r.error().message.find("triangles") != std::string::npos)
        << r.error().message;
}

TEST(GltfErrors, BufferUriThatIsNotARegularFile) {
    TempDir dir;
    fs::create_directories(dir.path() / "folder");
    for (const char* uri : {".", "/", "folder", "%00.bin", "folder/"}) {
        std::string text = triangle_gltf(R"([{"mesh": 0}])");
        text.replace(text.find(R"("uri": "tri.bin")"), 16, R"("uri": ")" + std::string(uri) + "\"");
        auto p = dir.write("uri.gltf", text);
        auto r = load_gltf(p);
        expect_error(r, p, "gltf");
        if (r) continue;
        const std::string& msg = r.error().message;
        EXPECT_TRUE(msg.find("a directory, not a regular file") != std::string::npos ||
                    msg.find("NUL") != std::string::npos)
            << uri << ": " << msg;
        EXPECT_EQ(msg.find('\0'), std::string::npos) << uri;
    }
}

TEST(GltfErrors, MeshFileThatIsAFifoOrDevice) {
    TempDir dir;
    fs::path fifo = dir.path() / "pipe.glb";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto r = load_gltf(fifo);
    expect_error(r, fifo, "file");
    if (!r) {
        EXPECT_NE(r.error().message.find("a FIFO, not a regular file"), std::string::npos) << r.error().message;
    }
    auto z = load_gltf("/dev/zero");
    ASSERT_FALSE(z);
    EXPECT_NE(z.error().message.find("a character device"), std::string::npos) << z.error().message;
}

TEST(GltfErrors, DeeplyNestedJsonIsRefusedBeforeParsing) {
    TempDir dir;
    dir.write("tri.bin", bytes_of(kTriangle));
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    // At the top level, inside a mesh, and in a string (where brackets do not count: that file loads).
    std::string top = triangle_gltf(R"([{"mesh": 0}])");
    top.insert(1, R"("extras": {"a": )" + deep + "}, ");
    auto p = dir.write("top.gltf", top);
    auto r = load_gltf(p);
    expect_error(r, p, "json");
    if (!r) {
        EXPECT_NE(r.error().message.find("nested deeper than 64"), std::string::npos) << r.error().message;
    }

    std::string in_mesh = triangle_gltf(R"([{"mesh": 0}])");
    in_mesh.replace(in_mesh.find(R"("meshes": [{)"), 12, R"("meshes": [{"extras": )" + deep + ", ");
    p = dir.write("mesh.gltf", in_mesh);
    expect_error(load_gltf(p), p, "json");

    std::string in_string = triangle_gltf(R"([{"mesh": 0}])");
    in_string.insert(1, R"("extras": {"s": "[[[[\"[[[[)" + std::string(1000, '{') + R"("}, )");
    p = dir.write("string.gltf", in_string);
    auto ok = load_gltf(p);
    EXPECT_TRUE(ok) << ok.error().message;

    // The JSON chunk of a .glb.
    std::string json = R"({"asset": {"version": "2.0"}, "extras": )" + deep + "}";
    while (json.size() % 4) json += ' ';
    std::string glb = "glTF";
    auto u32 = [&](uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(uint32_t(12 + 8 + json.size()));
    u32(uint32_t(json.size()));
    glb += "JSON";
    glb += json;
    p = dir.write("deep.glb", glb);
    expect_error(load_gltf(p), p, "json");
}

TEST(GltfErrors, TinygltfErrorsAreOneShortLine) {
    TempDir dir;
    // A data URI that does not decode: tinygltf quotes it whole (3,000 characters of base64).
    std::string text = triangle_gltf(R"([{"mesh": 0}])");
    text.replace(text.find(R"("uri": "tri.bin")"), 16,
                 R"("uri": "data:application/octet-stream;base64,)" + std::string(3000, 'A') + "\n\x1b[2J\"");
    auto p = dir.write("b64.gltf", text);
    auto r = load_gltf(p);
    expect_error(r, p, "gltf");
    if (!r) {
        EXPECT_LT(r.error().message.size(), 300u) << r.error().message;
        EXPECT_EQ(r.error().message.find('\x1b'), std::string::npos);
    }
}

TEST(Shapes, Plane) {
    Mesh m = make_plane({4.0f, 2.0f});
    ASSERT_EQ(m.triangle_count(), 2u);
    const Bounds b = bounds_of(m);
    EXPECT_EQ(b.lo, glm::vec3(-2.0f, 0.0f, -1.0f));
    EXPECT_EQ(b.hi, glm::vec3(2.0f, 0.0f, 1.0f));
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], c1 = m.positions[m.indices[t + 1]],
                        c2 = m.positions[m.indices[t + 2]];
        EXPECT_GT(glm::cross(c1 - a, c2 - a).y, 0.0f);  // counter-clockwise seen from +Y
    }
    for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0.0f, 1.0f, 0.0f));
}

TEST(Shapes, Sphere) {
    const uint32_t bands = 12;
    Mesh m = make_sphere(2.0f, bands);
    EXPECT_EQ(m.triangle_count(), size_t(4) * bands * (bands - 1));
    ASSERT_EQ(m.positions.size(), m.normals.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(m.positions[i]), 2.0f, 1e-5f);
        EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
        EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0.0f);
    }
    double area = 0.0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 face = glm::cross(b - a, c - a);
        EXPECT_GT(glm::length(face), 0.0f);                  // no degenerate pole triangles
        EXPECT_GT(glm::dot(face, a + b + c), 0.0f);          // counter-clockwise seen from outside
        area += 0.5 * glm::length(face);
    }
    EXPECT_NEAR(area, 4.0 * 3.14159265 * 4.0, 0.05 * 4.0 * 3.14159265 * 4.0);
    EXPECT_EQ(make_sphere(1.0f, 0).triangle_count(), 8u);  // bands raised to 2
}

TEST(Shapes, Placement) {
    Mesh m = make_sphere(1.0f, 8);
    apply_placement(m, 3.0f, {1.0f, 2.0f, 3.0f});
    Bounds b = bounds_of(m);
    EXPECT_NEAR(b.center().y, 2.0f, 1e-5f);
    EXPECT_NEAR(b.extent().y, 6.0f, 1e-5f);
    EXPECT_TRUE(bounds_of(Mesh{}).empty());

    Mesh mirrored = make_plane({1.0f, 1.0f});
    apply_placement(mirrored, -1.0f, glm::vec3(0.0f));
    for (size_t t = 0; t < mirrored.indices.size(); t += 3) {
        const glm::vec3 a = mirrored.positions[mirrored.indices[t]], c1 = mirrored.positions[mirrored.indices[t + 1]],
                        c2 = mirrored.positions[mirrored.indices[t + 2]];
        EXPECT_GT(glm::dot(glm::cross(c1 - a, c2 - a), mirrored.normals[mirrored.indices[t]]), 0.0f);
    }
}

}  // namespace
}  // namespace ff
