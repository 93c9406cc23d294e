// Scene file parsing: values, defaults, warnings, every class of error, path resolution, the default scene.
#include "scene/scene.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

void expect_vec(glm::vec3 v, float x, float y, float z) {
    EXPECT_FLOAT_EQ(v.x, x);
    EXPECT_FLOAT_EQ(v.y, y);
    EXPECT_FLOAT_EQ(v.z, z);
}

std::string error_of(const std::string& text) {
    auto r = parse_scene_json(text, "/some/where/scene.json");
    if (r) return "(parsed without error)";
    return r.error().message;
}

const char* full_scene = R"({
  "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y": 50, "width": 320, "height": 200},
  "background": [0.1, 0.2, 0.3, 0.5],
  "ambient": [0.01, 0.02, 0.03],
  "lights": [
    {"type": "directional", "direction": [0, -2, 0], "color": [1, 0.5, 0.25], "intensity": 2},
    {"type": "spot", "position": [1, 4, 1], "direction": [0, 0, -3], "cone_deg": 20, "color": [1, 1, 1],
     "intensity": 5}
  ],
  "meshes": [
    {"file": "models/head.glb", "color": [0.7, 0.5, 0.4], "scale": 2.0, "translate": [0, 1, 0]},
    {"shape": "plane", "size": [3, 4], "color": [0.5, 0.5, 0.5], "translate": [0, -0.1, 0]},
    {"shape": "sphere", "radius": 0.25, "subdivisions": 32, "scale": 1.5}
  ],
  "hair": [
    {"file": "strands/a.hair", "thickness": 0.001, "diffuse": [0.3, 0.2, 0.1], "specular": [0.4, 0.4, 0.4],
     "shininess": 80, "shift_deg": -5, "ambient": [0.02, 0.02, 0.02], "transparency": 0.25, "scale": 0.01,
     "translate": [0, 1.5, 0]},
    {"generator": "scalp", "seed": 7, "count": 1234, "segments": 12, "length": 0.4, "curl": 0.02,
     "curl_period": 0.05, "wave": 0.01, "fall": 0.8, "sphere": {"center": [0, 1.4, 0], "radius": 0.28},
     "coverage_deg": 95, "mesh": 2, "diffuse": [0.1, 0.1, 0.1]},
    {"generator": "fur", "mesh": 0, "count": 500, "segments": 3, "length": 0.02, "bend": 0.5, "seed": 3},
    {"generator": "grass", "count": 900, "segments": 5, "size": [2, 3], "center": [0, 0, 1], "height": 0.3,
     "height_jitter": 0.2, "bend": 0.6, "thickness": 0.004}
  ]
})";

TEST(Scene, FullSceneParsesToExpectedValues) {
    TempDir dir;
    fs::path file = dir.write("scene.json", full_scene);
    auto r = load_scene_file(file);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
    const Scene& s = r->scene;
    EXPECT_EQ(s.source, fs::absolute(file).lexically_normal());

    expect_vec(s.camera.eye, 1, 2, 3);
    expect_vec(s.camera.target, 0, 1, 0);
    expect_vec(s.camera.up, 0, 1, 0);
    EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 50.0f);
    EXPECT_EQ(s.camera.width, 320u);
    EXPECT_EQ(s.camera.height, 200u);
    EXPECT_EQ(s.background, glm::vec4(0.1f, 0.2f, 0.3f, 0.5f));
    expect_vec(s.ambient, 0.01f, 0.02f, 0.03f);

    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, LightType::directional);
    expect_vec(s.lights[0].direction, 0, -1, 0);  // normalized
    expect_vec(s.lights[0].color, 1, 0.5f, 0.25f);
    EXPECT_FLOAT_EQ(s.lights[0].intensity, 2.0f);
    EXPECT_EQ(s.lights[1].type, LightType::spot);
    expect_vec(s.lights[1].position, 1, 4, 1);
    expect_vec(s.lights[1].direction, 0, 0, -1);
    EXPECT_FLOAT_EQ(s.lights[1].cone_deg, 20.0f);
    EXPECT_FLOAT_EQ(s.lights[1].intensity, 5.0f);

    ASSERT_EQ(s.meshes.size(), 3u);
    EXPECT_EQ(s.meshes[0].kind, ShapeKind::file);
    EXPECT_EQ(s.meshes[0].file, dir.path() / "models/head.glb");
    ASSERT_TRUE(s.meshes[0].color);
    expect_vec(*s.meshes[0].color, 0.7f, 0.5f, 0.4f);
    EXPECT_FLOAT_EQ(s.meshes[0].placement.scale, 2.0f);
    expect_vec(s.meshes[0].placement.translate, 0, 1, 0);
    EXPECT_EQ(s.meshes[1].kind, ShapeKind::plane);
    EXPECT_EQ(s.meshes[1].plane_size, glm::vec2(3, 4));
    expect_vec(s.meshes[1].placement.translate, 0, -0.1f, 0);
    EXPECT_EQ(s.meshes[2].kind, ShapeKind::sphere);
    EXPECT_FLOAT_EQ(s.meshes[2].sphere_radius, 0.25f);
    EXPECT_EQ(s.meshes[2].sphere_subdivisions, 32u);
    EXPECT_FLOAT_EQ(s.meshes[2].placement.scale, 1.5f);
    EXPECT_FALSE(s.meshes[2].color);

    ASSERT_EQ(s.hair.size(), 4u);
    const HairDesc& f = s.hair[0];
    EXPECT_EQ(f.kind, HairSourceKind::file);
    EXPECT_EQ(f.file, dir.path() / "strands/a.hair");
    ASSERT_TRUE(f.thickness && f.diffuse && f.transparency);
    EXPECT_FLOAT_EQ(*f.thickness, 0.001f);
    expect_vec(*f.diffuse, 0.3f, 0.2f, 0.1f);
    expect_vec(f.specular, 0.4f, 0.4f, 0.4f);
    EXPECT_FLOAT_EQ(f.shininess, 80.0f);
    EXPECT_FLOAT_EQ(f.shift_deg, -5.0f);
    expect_vec(f.ambient, 0.02f, 0.02f, 0.02f);
    EXPECT_FLOAT_EQ(*f.transparency, 0.25f);
    EXPECT_FLOAT_EQ(f.placement.scale, 0.01f);
    expect_vec(f.placement.translate, 0, 1.5f, 0);

    const HairDesc& sc = s.hair[1];
    EXPECT_EQ(sc.kind, HairSourceKind::scalp);
    EXPECT_EQ(sc.seed, 7u);
    EXPECT_EQ(sc.scalp.count, 1234u);
    EXPECT_EQ(sc.scalp.segments, 12u);
    EXPECT_FLOAT_EQ(sc.scalp.length, 0.4f);
    EXPECT_FLOAT_EQ(sc.scalp.curl, 0.02f);
    EXPECT_FLOAT_EQ(sc.scalp.curl_period, 0.05f);
    EXPECT_FLOAT_EQ(sc.scalp.wave, 0.01f);
    EXPECT_FLOAT_EQ(sc.scalp.fall, 0.8f);
    expect_vec(sc.scalp.sphere_center, 0, 1.4f, 0);
    EXPECT_FLOAT_EQ(sc.scalp.sphere_radius, 0.28f);
    EXPECT_FLOAT_EQ(sc.scalp.coverage_deg, 95.0f);
    EXPECT_EQ(sc.scalp.mesh, std::optional<uint32_t>(2));
    EXPECT_FALSE(sc.thickness);
    EXPECT_FALSE(sc.transparency);

    const HairDesc& fur = s.hair[2];
    EXPECT_EQ(fur.kind, HairSourceKind::fur);
    EXPECT_EQ(fur.seed, 3u);
    EXPECT_EQ(fur.fur.mesh, 0u);
    EXPECT_EQ(fur.fur.count, 500u);
    EXPECT_EQ(fur.fur.segments, 3u);
    EXPECT_FLOAT_EQ(fur.fur.length, 0.02f);
    EXPECT_FLOAT_EQ(fur.fur.bend, 0.5f);

    const HairDesc& g = s.hair[3];
    EXPECT_EQ(g.kind, HairSourceKind::grass);
    EXPECT_EQ(g.grass.count, 900u);
    EXPECT_EQ(g.grass.segments, 5u);
    EXPECT_EQ(g.grass.size, glm::vec2(2, 3));
    expect_vec(g.grass.center, 0, 0, 1);
    EXPECT_FLOAT_EQ(g.grass.height, 0.3f);
    EXPECT_FLOAT_EQ(g.grass.height_jitter, 0.2f);
    EXPECT_FLOAT_EQ(g.grass.bend, 0.6f);
    EXPECT_FLOAT_EQ(*g.thickness, 0.004f);
}

TEST(Scene, EmptyObjectGivesTheHeaderDefaults) {
    auto r = parse_scene_json("{}", "scene.json");
    ASSERT_TRUE(r) << r.error().message;
    const Scene& s = r->scene;
    Scene d;
    EXPECT_EQ(s.camera.eye, d.camera.eye);
    EXPECT_EQ(s.camera.width, d.camera.width);
    EXPECT_EQ(s.background, d.background);
    EXPECT_EQ(s.ambient, d.ambient);
    EXPECT_TRUE(s.lights.empty() && s.meshes.empty() && s.hair.empty());
    EXPECT_TRUE(r->warnings.empty());
}

TEST(Scene, EntryDefaultsComeFromTheHeader) {
    auto r = parse_scene_json(R"({"lights": [{}], "meshes": [{"shape": "sphere"}], "hair": [{"generator": "grass"}]})",
                              "scene.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->scene.lights[0].type, LightType::directional);
    EXPECT_EQ(r->scene.lights[0].direction, glm::vec3(0, -1, 0));
    EXPECT_EQ(r->scene.meshes[0].sphere_subdivisions, MeshDesc{}.sphere_subdivisions);
    EXPECT_EQ(r->scene.hair[0].grass.count, GrassParams{}.count);
    EXPECT_EQ(r->scene.hair[0].seed, 1u);
}

TEST(Scene, UnknownKeysAreWarnings) {
    auto r = parse_scene_json(R"({
        "comment": "hello",
        "lights": [{"type": "spot", "colour": [1, 0, 0]}],
        "hair": [{"generator": "scalp", "sphere": {"centre": [0, 0, 0]}}],
        "camera": {"fov": 30}
    })", "dir/scene.json");
    ASSERT_TRUE(r) << r.error().message;
    std::vector<std::string> expected = {
        "scene.json: camera.fov: unknown key (ignored)",
        "scene.json: lights[0].colour: unknown key (ignored)",
        "scene.json: hair[0].sphere.centre: unknown key (ignored)",
        "scene.json: comment: unknown key (ignored)",
    };
    auto w = r->warnings;
    std::ranges::sort(w);
    std::ranges::sort(expected);
    EXPECT_EQ(w, expected);
}

TEST(Scene, KeysOfAnotherKindAreWarnings) {
    auto r = parse_scene_json(R"({
        "lights": [{"type": "directional", "cone_deg": 10}],
        "meshes": [{"shape": "plane", "radius": 2}],
        "hair": [{"generator": "grass", "scale": 2}]
    })", "scene.json");
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->warnings.size(), 3u);
    for (const auto& w : r->warnings) EXPECT_TRUE(w.ends_with("(ignored)")) << w;
    EXPECT_NE(r->warnings[0].find("lights[0].cone_deg"), std::string::npos) << r->warnings[0];
}

struct ErrorCase {
    const char* json;
    const char* field;    // the JSON path that must appear in the message
    const char* problem;  // and a fragment of the explanation
};

class SceneErrors : public testing::TestWithParam<ErrorCase> {};

TEST_P(SceneErrors, NameTheFileAndTheField) {
    const ErrorCase& c = GetParam();
    std::string msg = error_of(c.json);
    EXPECT_TRUE(msg.starts_with("scene.json: ")) << msg;
    EXPECT_NE(msg.find(std::string(": ") + c.field + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    All, SceneErrors,
    testing::Values(
        // wrong types
        ErrorCase{R"({"camera": 3})", "camera", "expected an object, got 3"},
        ErrorCase{R"({"camera": {"eye": [0, 1]}})", "camera.eye", "expected an array of 3 numbers"},
        ErrorCase{R"({"camera": {"eye": [0, "1", 2]}})", "camera.eye[1]", "got \"1\""},
        ErrorCase{R"({"camera": {"width": "640"}})", "camera.width", "expected an integer in [1, 16384]"},
        ErrorCase{R"({"lights": {}})", "lights", "expected an array, got an object"},
        ErrorCase{R"({"lights": [3]})", "lights[0]", "expected an object"},
        ErrorCase{R"({"background": [0, 0, 0]})", "background", "expected an array of 4 numbers"},
        ErrorCase{R"({"lights": [{"type": 1}]})", "lights[0].type", "expected a string"},
        ErrorCase{R"({"lights": [{"intensity": null}]})", "lights[0].intensity", "got null"},
        ErrorCase{R"({"lights": [{"intensity": true}]})", "lights[0].intensity", "got true"},
        // non-finite and huge values
        ErrorCase{R"({"camera": {"fov_y": 1e400}})", "camera.fov_y", "expected a finite number"},
        ErrorCase{R"({"lights": [{}, {"color": [1, -1e999, 0]}]})", "lights[1].color[1]", "expected a finite number"},
        ErrorCase{R"({"camera": {"eye": [0, 1e30, 0]}})", "camera.eye[1]", "magnitude <= 1e18"},
        // ranges
        ErrorCase{R"({"camera": {"width": 0}})", "camera.width", "got 0"},
        ErrorCase{R"({"camera": {"height": 16385}})", "camera.height", "got 16385"},
        ErrorCase{R"({"camera": {"width": 2.5}})", "camera.width", "got 2.5"},
        ErrorCase{R"({"camera": {"fov_y": 180}})", "camera.fov_y", "expected a number in (0, 180), got 180"},
        ErrorCase{R"({"camera": {"fov_y": 0}})", "camera.fov_y", "(0, 180)"},
        ErrorCase{R"({"lights": [{}, {"type": "spot", "cone_deg": 95}]})", "lights[1].cone_deg",
                  "expected a number in (0, 90), got 95"},
        ErrorCase{R"({"lights": [{"intensity": -1}]})", "lights[0].intensity", "expected a number >= 0, got -1"},
        ErrorCase{R"({"lights": [{"color": [1, -0.5, 0]}]})", "lights[0].color[1]", ">= 0"},
        ErrorCase{R"({"ambient": [0, 0, -1]})", "ambient[2]", ">= 0"},
        ErrorCase{R"({"background": [0, 0, 0, 2]})", "background[3]", "[0, 1]"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "count": 0}]})", "hair[0].count", "[1, 10000000]"},
        ErrorCase{R"({"hair": [{"generator": "grass", "count": 10000001}]})", "hair[0].count", "got 10000001"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "segments": 0}]})", "hair[0].segments", "[1, 1000]"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "segments": 1001}]})", "hair[0].segments", "got 1001"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "count": 10000000, "segments": 1000}]})", "hair[0].count",
                  "points"},
        ErrorCase{R"({"hair": [{"file": "a.hair", "thickness": 0}]})", "hair[0].thickness", "> 0"},
        ErrorCase{R"({"hair": [{"file": "a.hair", "scale": -1}]})", "hair[0].scale", "> 0"},
        ErrorCase{R"({"meshes": [{"shape": "plane", "scale": 0}]})", "meshes[0].scale", "> 0"},
        ErrorCase{R"({"meshes": [{"shape": "plane", "size": [1, 0]}]})", "meshes[0].size[1]", "> 0"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "fall": 1.5}]})", "hair[0].fall", "[0, 1]"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "sphere": {"radius": 0}}]})", "hair[0].sphere.radius", "> 0"},
        ErrorCase{R"({"hair": [{"generator": "grass", "seed": -1}]})", "hair[0].seed", "integer"},
        // geometry that cannot be used
        ErrorCase{R"({"lights": [{"direction": [0, 0, 0]}]})", "lights[0].direction", "non-zero"},
        ErrorCase{R"({"camera": {"eye": [0, 1, 2], "target": [0, 1, 2]}})", "camera.target", "same point"},
        ErrorCase{R"({"camera": {"eye": [0, 5, 0], "target": [0, 1, 0]}})", "camera.up", "parallel"},
        ErrorCase{R"({"camera": {"up": [0, 0, 0]}})", "camera.up", "non-zero"},
        // references and entry kinds
        ErrorCase{R"({"meshes": [{"shape": "plane"}], "hair": [{"generator": "fur", "mesh": 1}]})", "hair[0].mesh",
                  "got 1"},
        ErrorCase{R"({"hair": [{"generator": "fur"}]})", "hair[0].mesh", "no meshes"},
        ErrorCase{R"({"hair": [{"generator": "scalp", "mesh": 0}]})", "hair[0].mesh", "no meshes"},
        ErrorCase{R"({"hair": [{"file": "a.hair", "generator": "scalp"}]})", "hair[0]", "both"},
        ErrorCase{R"({"meshes": [{"file": "a.glb", "shape": "plane"}]})", "meshes[0]", "both"},
        ErrorCase{R"({"meshes": [{"color": [1, 1, 1]}]})", "meshes[0]", "\"shape\""},
        ErrorCase{R"({"hair": [{}]})", "hair[0]", "\"generator\""},
        ErrorCase{R"({"lights": [{"type": "point"}]})", "lights[0].type", "unknown light type \"point\""},
        ErrorCase{R"({"hair": [{"generator": "moss"}]})", "hair[0].generator", "unknown generator \"moss\""},
        ErrorCase{R"({"meshes": [{"shape": "cube"}]})", "meshes[0].shape", "unknown shape \"cube\""},
        ErrorCase{R"({"hair": [{"file": ""}]})", "hair[0].file", "empty"},
        ErrorCase{R"({"hair": [{"file": "a.obj"}]})", "hair[0].file", ".hair or .tfx"},
        ErrorCase{R"({"meshes": [{"file": "a.obj"}]})", "meshes[0].file", ".glb or .gltf"}));

TEST(Scene, ErrorMessageIsExact) {
    EXPECT_EQ(error_of(R"({"lights": [{}, {"type": "spot", "cone_deg": 95}]})"),
              "scene.json: lights[1].cone_deg: expected a number in (0, 90), got 95");
}

TEST(Scene, TopLevelMustBeAnObject) {
    std::string msg = error_of("[1, 2]");
    EXPECT_TRUE(msg.starts_with("scene.json: ")) << msg;
    EXPECT_NE(msg.find("top level"), std::string::npos) << msg;
}

TEST(Scene, MalformedJsonGivesLineAndColumn) {
    // Positions are those of the last byte the parser read: for the trailing comma, the "}" that follows it.
    std::string text = "{\n  \"camera\": {\n    \"fov_y\": 30,\n  }\n}\n";
    std::string msg = error_of(text);
    EXPECT_TRUE(msg.starts_with("scene.json: line 4, column 3: malformed JSON: ")) << msg;

    msg = error_of("{\"a\": 1,\n \"b\": x}");
    EXPECT_TRUE(msg.starts_with("scene.json: line 2, column 7: ")) << msg;

    msg = error_of("{\"camera\": {");
    EXPECT_TRUE(msg.starts_with("scene.json: line 1, column 13: ")) << msg;

    msg = error_of("");
    EXPECT_TRUE(msg.starts_with("scene.json: line 1, column 1: ")) << msg;

    msg = error_of("{} trailing");  // "tra" is where it stops being a possible "true"
    EXPECT_TRUE(msg.starts_with("scene.json: line 1, column 6: ")) << msg;

    msg = error_of("{\r\n\"a\": [1,,]}");
    EXPECT_TRUE(msg.starts_with("scene.json: line 2, column 9: ")) << msg;
}

TEST(Scene, NumberOverflowNamesFieldAndPosition) {
    std::string msg = error_of("{\"hair\": [\n {\"generator\": \"grass\", \"size\": [1, 1e400]}]}");
    EXPECT_EQ(msg, "scene.json: hair[0].size[1]: expected a finite number, got 1e400 (line 2, column 37)");
}

TEST(Scene, DeepNestingIsRejected) {
    std::string text = "{\"x\": " + std::string(10000, '[') + std::string(10000, ']') + "}";
    std::string msg = error_of(text);
    EXPECT_NE(msg.find("nested deeper"), std::string::npos) << msg;
}

// A generator's count and segments within their own limits, but billions of points: the parser names the entry.
TEST(Scene, GeneratorPointTotalIsBounded) {
    std::string msg = error_of(R"({"hair": [{"generator": "grass", "count": 10000000, "segments": 400}]})");
    EXPECT_EQ(msg, "scene.json: hair[0].count: count x (segments + 1) = 10000000 x 401 = 4010000000 points exceeds the "
                   "limit of " + std::to_string(max_generated_points)) << msg;
    // Each entry within the limit, together over it.
    const std::string half = R"({"generator": "grass", "count": 4000000, "segments": 4})";  // 20M points
    msg = error_of(R"({"hair": [)" + half + ", " + half + "]}");
    EXPECT_NE(msg.find("scene.json: hair[1]: the generator entries up to this one need 40000000 points"),
              std::string::npos) << msg;
    EXPECT_EQ(error_of(R"({"hair": [)" + half + "]}"), "(parsed without error)");
}

// Values from the file are echoed quoted, escaped and shortened: an error stays one readable line.
TEST(Scene, EchoedValuesAreEscapedAndShort) {
    std::string msg = error_of(R"({"lights": [{"type": "spot\n\u001b[2J"}]})");
    EXPECT_NE(msg.find(R"(unknown light type "spot\n\x1b[2J")"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\x1b'), std::string::npos) << msg;

    msg = error_of(R"({"hair": [{"generator": ")" + std::string(10000, 'g') + R"("}]})");
    EXPECT_NE(msg.find("hair[0].generator"), std::string::npos) << msg;
    EXPECT_LT(msg.size(), 200u) << msg;
    EXPECT_NE(msg.find("...\""), std::string::npos) << msg;

    msg = error_of(R"({"camera": {"fov_y": )" + std::string(400, '9') + "}}");
    EXPECT_NE(msg.find("camera.fov_y"), std::string::npos) << msg;
    EXPECT_LT(msg.size(), 200u) << msg;

    // A key is part of the field path: shown quoted and escaped when it is not a plain name.
    std::string text = R"({"camera": {"bad\nkey": 1}})";
    auto r = parse_scene_json(text, "s.json");
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_NE(r->warnings[0].find(R"(camera."bad\nkey")"), std::string::npos) << r->warnings[0];
    EXPECT_EQ(r->warnings[0].find('\n'), std::string::npos) << r->warnings[0];

    // A syntax error quoting a huge token stays short too.
    msg = error_of("{\"x\": \"" + std::string(5000, 'y'));
    EXPECT_LT(msg.size(), 300u) << msg;
}

TEST(Scene, MissingFileCannotOpen) {
    TempDir dir;
    fs::path p = dir.path() / "nope.json";
    auto r = load_scene_file(p);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, p.string() + ": cannot open: " + std::strerror(ENOENT));

    auto d = load_scene_file(dir.path());
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error().message, dir.path().string() + ": cannot open: a directory, not a regular file");
}

// Only regular files are read: /dev/zero would never end, a FIFO would block forever.
TEST(Scene, SpecialFilesAreRefusedByKind) {
    auto z = load_scene_file("/dev/zero");
    ASSERT_FALSE(z);
    EXPECT_EQ(z.error().message, "/dev/zero: cannot open: a character device, not a regular file");

    TempDir dir;
    fs::path fifo = dir.path() / "scene.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto f = load_scene_file(fifo);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().message, fifo.string() + ": cannot open: a FIFO, not a regular file");
}

TEST(Scene, UnreadableFileCannotOpen) {
    if (::geteuid() == 0) GTEST_SKIP() << "root can read anything";
    TempDir dir;
    fs::path p = dir.write("scene.json", "{}");
    fs::permissions(p, fs::perms::none);
    auto r = load_scene_file(p);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, p.string() + ": cannot open: " + std::strerror(EACCES));
}

TEST(Scene, ErrorsFromAFileNameTheFile) {
    TempDir dir;
    fs::path p = dir.write("my_scene.json", R"({"camera": {"fov_y": -1}})");
    auto r = load_scene_file(p);
    ASSERT_FALSE(r);
    EXPECT_TRUE(r.error().message.starts_with("my_scene.json: camera.fov_y: ")) << r.error().message;
}

TEST(Scene, RelativePathsResolveAgainstTheSceneFolder) {
    TempDir dir;
    fs::path abs_hair = dir.path() / "elsewhere" / "b.tfx";
    fs::path p = dir.write("scenes/sub/scene.json", R"({
        "meshes": [{"file": "models/../models/head.GLB"}],
        "hair": [{"file": "../strands/a.hair"}, {"file": ")" + abs_hair.string() + R"("}]
    })");
    auto r = load_scene_file(p);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->scene.meshes[0].file, dir.path() / "scenes/sub/models/head.GLB");
    EXPECT_EQ(r->scene.hair[0].file, dir.path() / "scenes/strands/a.hair");
    EXPECT_EQ(r->scene.hair[1].file, abs_hair);
    EXPECT_TRUE(r->scene.meshes[0].file.is_absolute());
}

TEST(Scene, RelativeScenePathResolvesAgainstTheWorkingDirectory) {
    auto r = parse_scene_json(R"({"hair": [{"file": "a.hair"}]})", "scenes/x.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->scene.hair[0].file, (fs::current_path() / "scenes/a.hair").lexically_normal());
    EXPECT_EQ(r->scene.source, (fs::current_path() / "scenes/x.json").lexically_normal());
}

TEST(Scene, IntegersWrittenAsFloatsAreAccepted) {
    auto r = parse_scene_json(R"({"camera": {"width": 320.0}})", "scene.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->scene.camera.width, 320u);
}

TEST(Scene, TinyDirectionsStillNormalize) {
    auto r = parse_scene_json(R"({"lights": [{"direction": [1e-30, 0, 1e-30]}]})", "scene.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(glm::length(r->scene.lights[0].direction), 1.0f, 1e-6f);
}

TEST(Scene, DefaultSceneIsValid) {
    Scene s = default_scene();
    EXPECT_TRUE(s.source.empty());
    EXPECT_GE(s.camera.width, 1u);
    EXPECT_GE(s.camera.height, 1u);
    EXPECT_LE(s.camera.width * s.camera.height, 640u * 480u);  // renders quickly on a CPU
    EXPECT_GT(s.camera.fov_y_deg, 0.0f);
    EXPECT_LT(s.camera.fov_y_deg, 180.0f);
    glm::vec3 view = s.camera.target - s.camera.eye;
    ASSERT_GT(glm::length(view), 0.0f);
    EXPECT_GT(glm::length(glm::cross(glm::normalize(view), glm::normalize(s.camera.up))), 0.1f);

    ASSERT_FALSE(s.lights.empty());
    bool has_spot = false;
    for (const LightDesc& l : s.lights) {
        EXPECT_NEAR(glm::length(l.direction), 1.0f, 1e-6f);
        EXPECT_GE(l.intensity, 0.0f);
        if (l.type == LightType::spot) {
            has_spot = true;
            EXPECT_GT(l.cone_deg, 0.0f);
            EXPECT_LT(l.cone_deg, 90.0f);
        }
    }
    EXPECT_TRUE(has_spot);

    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].kind, ShapeKind::plane);
    EXPECT_EQ(s.meshes[1].kind, ShapeKind::sphere);

    ASSERT_EQ(s.hair.size(), 1u);
    const HairDesc& h = s.hair[0];
    EXPECT_EQ(h.kind, HairSourceKind::scalp);
    EXPECT_EQ(h.scalp.count, 20000u);
    EXPECT_EQ(h.scalp.segments, 24u);
    ASSERT_TRUE(h.thickness);
    EXPECT_GT(*h.thickness, 0.0f);
    // The scalp sphere is the head sphere, so the roots sit on the visible head.
    EXPECT_EQ(h.scalp.sphere_center, s.meshes[1].placement.translate);
    EXPECT_FLOAT_EQ(h.scalp.sphere_radius, s.meshes[1].sphere_radius * s.meshes[1].placement.scale);
    // The spot light points at the head.
    const LightDesc& spot = s.lights[0];
    glm::vec3 to_head = glm::normalize(h.scalp.sphere_center - spot.position);
    EXPECT_GT(glm::dot(to_head, spot.direction), std::cos(glm::radians(spot.cone_deg)));
}

}  // namespace
}  // namespace ff
