// The real filiform-view binary in scripted mode under a virtual X server (xvfb-run), with the
// validation layer on: its full-quality frame must be filiform-render's frame, a resize must go
// through swapchain recreation cleanly, and a bad scene must fail with one error line.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_support.h"

#include "io/image_io.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

using cli_test::quoted;
using test::read_file;

// A small scene: a sphere with a few hundred strands under one directional light, at 96x72, so
// that a frame takes milliseconds on lavapipe even with the validation layer.
const char* small_scene = R"({
  "camera": {"eye": [0, 1.5, 1.6], "target": [0, 1.4, 0], "fov_y": 35, "width": 96, "height": 72},
  "background": [0.55, 0.62, 0.7, 1],
  "lights": [ {"type": "directional", "direction": [-0.6, -0.5, -0.7], "intensity": 1.0},
              {"type": "spot", "position": [0.8, 2.6, 1.0], "direction": [-0.8, -1.2, -1.0], "cone_deg": 30} ],
  "meshes": [ {"shape": "sphere", "radius": 0.3, "subdivisions": 24, "translate": [0, 1.4, 0]},
              {"shape": "plane", "size": [3, 3], "translate": [0, 1.0, 0]} ],
  "hair": [ {"generator": "scalp", "seed": 3, "count": 400, "segments": 8, "length": 0.4,
             "sphere": {"center": [0, 1.4, 0], "radius": 0.3}} ] })";

struct ViewerRun {
    int status = -1;
    std::string err;
};

class Viewer : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = ff::cli_test::fresh_test_dir("view");
        fs::create_directories(dir_ / "xdg");
        fs::permissions(dir_ / "xdg", fs::perms::owner_all);
        std::ofstream(dir_ / "scene.json") << small_scene;
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    static bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

    // Runs a build binary with the validation layer on; under xvfb-run when `x11`. The display
    // search starts at a number derived from the process id, so that tests run in parallel (ctest -j)
    // do not race for the same free display.
    // peak_kib: also the run's peak resident memory, Xvfb's included (cli_test::system_with_peak).
    ViewerRun run(const std::string& binary, const std::string& args, bool x11, long* peak_kib = nullptr) {
        fs::path err = dir_ / "stderr.txt";
        std::string cmd = "cd " + quoted(dir_) + " && ";
        if (x11) cmd += "xvfb-run -a -n " + std::to_string(100 + getpid() % 800) + " ";
        cmd += "env FF_VALIDATION=1 XDG_RUNTIME_DIR=" + quoted(dir_ / "xdg") + " " +
               quoted(cli_test::app(binary.c_str())) + " " + args + " 2>" + quoted(err) + " >/dev/null";
        int raw = peak_kib ? cli_test::system_with_peak(cmd, peak_kib) : std::system(cmd.c_str());
        ViewerRun r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.err = read_file(err);
        return r;
    }

    fs::path dir_;
};

double mean_rgb_difference(const FrameImage& a, const FrameImage& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 3; ++c) sum += std::abs(double(a.rgba[i][c]) - double(b.rgba[i][c]));
    return sum / (3.0 * double(a.rgba.size()));
}

// The viewer renders through the same Renderer as filiform-render (from a shared GpuScene, at the
// window's size = the scene camera's), so after 8-bit PNG quantization the two should agree to well
// under one level; 1/255 in linear RGB allows for nothing but rounding.
TEST_F(Viewer, ScreenshotMatchesRender) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    ViewerRun r = run("filiform-render", "scene.json -o render.png -q", false);
    ASSERT_EQ(r.status, 0) << r.err;
    ViewerRun v = run("filiform-view", "scene.json --frames 3 --screenshot view.png -q", true);
    ASSERT_EQ(v.status, 0) << v.err;
    EXPECT_EQ(v.err.find("validation"), std::string::npos) << v.err;
    auto a = read_frame(dir_ / "render.png");
    auto b = read_frame(dir_ / "view.png");
    ASSERT_TRUE(a.has_value()) << a.error().message;
    ASSERT_TRUE(b.has_value()) << b.error().message;
    ASSERT_EQ(b->width, 96u);
    ASSERT_EQ(b->height, 72u);
    ASSERT_EQ(a->width, b->width);
    ASSERT_EQ(a->height, b->height);
    EXPECT_LT(mean_rgb_difference(*a, *b), 1.0 / 255.0);
}

// Orbit (preview frames in between) and a resize at frame N/2: the swapchain and both renderers are
// rebuilt at the new size, and the last full-quality frame has it. Any validation message exits 3.
TEST_F(Viewer, ResizeAndOrbitRunClean) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    ViewerRun v =
        run("filiform-view", "scene.json --frames 6 --orbit 60 --resize 128x80 --screenshot view.png -q", true);
    ASSERT_EQ(v.status, 0) << v.err;
    EXPECT_EQ(v.err.find("validation"), std::string::npos) << v.err;
    auto b = read_frame(dir_ / "view.png");
    ASSERT_TRUE(b.has_value()) << b.error().message;
    EXPECT_EQ(b->width, 128u);
    EXPECT_EQ(b->height, 80u);
}

// Soak: 300 scripted frames orbiting a full turn (preview frames, the full frame at the end) peak at the
// same resident memory as 30 do. Each run's peak is its own process tree's (cli_test::system_with_peak; it once
// read the test binary's children so far, which let an earlier, larger run hide any growth), so a leak of
// 50 KiB a frame would show as 13 MiB.
TEST_F(Viewer, SoakHoldsMemoryFlat) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    long short_peak = 0, long_peak = 0;
    ViewerRun a = run("filiform-view", "scene.json --frames 30 --orbit 36 -q", true, &short_peak);
    ASSERT_EQ(a.status, 0) << a.err;
    ViewerRun b = run("filiform-view", "scene.json --frames 300 --orbit 360 -q", true, &long_peak);
    ASSERT_EQ(b.status, 0) << b.err;
    ASSERT_GT(short_peak, 0);
    EXPECT_LT(long_peak - short_peak, 16 * 1024) << "peak resident memory " << short_peak / 1024 << " MiB after 30 frames, "
                                                  << long_peak / 1024 << " MiB after 300";
    std::printf("[ soak     ] viewer peak resident memory: %ld MiB after 30 frames, %ld MiB after 300\n",
                short_peak / 1024, long_peak / 1024);
}

// A bad scene fails before any window opens: non-zero exit, one error line naming file and field.
// The hair-shadow modes are spelled as filiform-render spells them; a bad one is one error line, exit 2.
TEST_F(Viewer, HairShadowModesAsInFiliformRender) {
    ViewerRun v = run("filiform-view", "scene.json --hair-shadows opaque --frames 1", false);
    EXPECT_EQ(v.status, 2) << v.err;
    EXPECT_NE(v.err.find("error: --hair-shadows: expects binary, dom or none, got \"opaque\""), std::string::npos)
        << v.err;
    EXPECT_EQ(std::count(v.err.begin(), v.err.end(), '\n'), 1) << v.err;
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    for (const char* mode : {"dom", "binary", "none"}) {
        ViewerRun ok = run("filiform-view", std::string("scene.json --hair-shadows ") + mode + " --frames 1 -q", true);
        EXPECT_EQ(ok.status, 0) << mode << ": " << ok.err;
    }
}

TEST_F(Viewer, BadSceneFailsWithOneErrorLine) {
    std::ofstream(dir_ / "bad.json") << R"({"lights": [{"type": "spot", "cone_deg": 95}]})";
    ViewerRun v = run("filiform-view", "bad.json --frames 1 --screenshot view.png", false);
    EXPECT_NE(v.status, 0);
    int error_lines = 0;
    std::istringstream lines(v.err);
    for (std::string line; std::getline(lines, line);) error_lines += line.find("error") != std::string::npos;
    EXPECT_EQ(error_lines, 1) << v.err;
    EXPECT_NE(v.err.find("bad.json"), std::string::npos) << v.err;
    EXPECT_NE(v.err.find("cone_deg"), std::string::npos) << v.err;
    EXPECT_FALSE(fs::exists(dir_ / "view.png"));
}

}  // namespace
}  // namespace ff
