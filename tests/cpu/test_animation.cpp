// Animated scenes (scene/animation.h): keyframes are met exactly at their frames, interpolated linearly between
// and held outside; a turntable turns once in its frame count, about its axis, counter-clockwise seen from the
// axis's tip; frame patterns resolve per frame; and the parser names the field of every malformed animation.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "scene/animation.h"
#include "scene/scene.h"

namespace ff {
namespace {

Scene parse_ok(const std::string& text) {
    auto parsed = parse_scene_json(text, "anim.json");
    EXPECT_TRUE(parsed.has_value()) << (parsed ? "" : parsed.error().message);
    return parsed ? parsed->scene : Scene{};
}

std::string parse_error(const std::string& text) {
    auto parsed = parse_scene_json(text, "anim.json");
    EXPECT_FALSE(parsed.has_value());
    return parsed ? "" : parsed.error().message;
}

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Animation, CameraKeysAreExactAtKeysLinearBetweenHeldOutside) {
    Scene s = parse_ok(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y": 40,
        "keys": [{"frame": 30, "eye": [4, 0, 5], "fov_y": 20}, {"frame": 10, "eye": [0, 2, 5]}]}})");
    ASSERT_EQ(s.camera_keys.size(), 2u);
    EXPECT_EQ(s.camera_keys[0].frame, 10);  // sorted
    EXPECT_EQ(first_frame(s), 10);
    expect_near(scene_at_frame(s, 10).camera.eye, {0, 2, 5});
    expect_near(scene_at_frame(s, 30).camera.eye, {4, 0, 5});
    expect_near(scene_at_frame(s, 20).camera.eye, {2, 1, 5});
    expect_near(scene_at_frame(s, 15).camera.eye, {1, 1.5f, 5});
    EXPECT_NEAR(scene_at_frame(s, 20).camera.fov_y_deg, 30.0f, 1e-5f);  // a key without fov_y: the camera's (40)
    expect_near(scene_at_frame(s, 0).camera.eye, {0, 2, 5});
    expect_near(scene_at_frame(s, 99).camera.eye, {4, 0, 5});
    EXPECT_FALSE(is_animated(parse_ok(R"({"camera": {"eye": [0, 0, 5]}})")));
    EXPECT_EQ(scene_frame_range(s), (std::pair<int64_t, int64_t>{10, 30}));
    EXPECT_FALSE(scene_frame_range(parse_ok(R"({"hair": [{"file": "g.%03d.hair"}]})")).has_value());
    EXPECT_TRUE(is_animated(s));
}

TEST(Animation, TurntableTurnsOnceCounterClockwiseAboutItsAxis) {
    Scene s = parse_ok(R"({"camera": {"eye": [0, 1, 4], "target": [0, 1, 0],
        "turntable": {"frames": 8, "axis": [0, 2, 0], "first_frame": 3}}})");
    ASSERT_TRUE(s.turntable.has_value());
    EXPECT_EQ(first_frame(s), 3);
    EXPECT_EQ(scene_frame_range(s), (std::pair<int64_t, int64_t>{3, 10}));
    expect_near(scene_at_frame(s, 3).camera.eye, {0, 1, 4});
    expect_near(scene_at_frame(s, 3 + 8).camera.eye, {0, 1, 4});  // one turn
    // A quarter turn counter-clockwise seen from +Y takes +Z to +X.
    expect_near(scene_at_frame(s, 5).camera.eye, {4, 1, 0});
    expect_near(scene_at_frame(s, 7).camera.eye, {0, 1, -4});
    expect_near(scene_at_frame(s, 1).camera.eye, {-4, 1, 0});  // before the first frame it turns back
    expect_near(scene_at_frame(s, 5).camera.target, {0, 1, 0});
    for (int f = 0; f < 20; ++f) EXPECT_NEAR(glm::length(scene_at_frame(s, f).camera.eye - glm::vec3(0, 1, 0)), 4.0f, 1e-4f);
}

TEST(Animation, LightKeysAndFramePatterns) {
    Scene s = parse_ok(R"({
      "lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0],
                  "keys": [{"frame": 0, "intensity": 2}, {"frame": 4, "intensity": 0, "position": [4, 4, 0]}]}],
      "hair": [{"file": "groom.%04d.hair"}, {"file": "still.hair"}],
      "meshes": [{"file": "body_%d.glb"}]})");
    EXPECT_NEAR(scene_at_frame(s, 1).lights[0].intensity, 1.5f, 1e-6f);
    expect_near(scene_at_frame(s, 2).lights[0].position, {2, 4, 0});
    Scene f12 = scene_at_frame(s, 12);
    EXPECT_EQ(f12.hair[0].file.filename(), "groom.0012.hair");
    EXPECT_EQ(f12.hair[1].file.filename(), "still.hair");
    EXPECT_EQ(f12.meshes[0].file.filename(), "body_12.glb");
    EXPECT_EQ(format_frame("a.%09d.b", 7), "a.000000007.b");
    EXPECT_EQ(format_frame("plain", 7), "plain");
}

TEST(Animation, MalformedAnimationNamesTheField) {
    struct Case {
        const char* text;
        const char* expected;
    } cases[] = {
        {R"({"hair": [{"file": "groom.%s.hair"}]})", "anim.json: hair[0].file: a '%' that is not a frame pattern"},
        {R"({"hair": [{"file": "g.%04d.%04d.hair"}]})", "anim.json: hair[0].file: more than one '%'"},
        {R"({"meshes": [{"file": "m.%0d.glb"}]})", "anim.json: meshes[0].file: a '%' that is not a frame pattern"},
        {R"({"camera": {"keys": [{"frame": 1}, {"frame": 1}]}})", "anim.json: camera.keys[1].frame: frame 1 has two keys"},
        {R"({"camera": {"keys": [{"eye": [1, 2, 3]}]}})", "anim.json: camera.keys[0]: expected a \"frame\" key"},
        {R"({"camera": {"keys": [{"frame": -1}]}})", "anim.json: camera.keys[0].frame: expected an integer in [0, 9999999]"},
        {R"({"camera": {"keys": [], "turntable": {}}})", "anim.json: camera: has both \"keys\" and \"turntable\""},
        {R"({"camera": {"turntable": {"frames": 0}}})", "anim.json: camera.turntable.frames: expected an integer in [1, 1000000]"},
        {R"({"camera": {"turntable": {"axis": [0, 0, 0]}}})", "anim.json: camera.turntable.axis: expected a non-zero vector"},
        {R"({"camera": {"eye": [0, 0, 5], "keys": [{"frame": 2, "target": [0, 0, 5]}]}})",
         "anim.json: camera.keys[0]: the key's eye and target are the same point"},
        {R"({"lights": [{"keys": [{"frame": 1, "intensity": -1}]}]})",
         "anim.json: lights[0].keys[0].intensity: expected a number >= 0"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string e = parse_error(c.text);
        EXPECT_EQ(e.rfind(c.expected, 0), 0u) << e;
    }
}

}  // namespace
}  // namespace ff
