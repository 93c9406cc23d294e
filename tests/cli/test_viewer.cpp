// The real filiform-view binary in scripted mode under a virtual X server (xvfb-run), with the
// validation layer on: its full-quality frame must be filiform-render's frame, a resize must go
// through swapchain recreation cleanly, and a bad scene must fail with one error line.
#include <sys/resource.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
        const std::string cmd = command(binary, args, err, x11);
        int raw = peak_kib ? cli_test::system_with_peak(cmd, peak_kib) : std::system(cmd.c_str());
        ViewerRun r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.err = read_file(err);
        return r;
    }

    // The command line of a run (under xvfb-run when `x11`), also for spawn(). `no_quarantine`: under
    // AddressSanitizer without its quarantine, which keeps freed memory resident on purpose and would read as
    // growth (as cli_test::system_with_peak does); LeakSanitizer still checks the run.
    std::string command(const std::string& binary, const std::string& args, const fs::path& err, bool x11 = true,
                        bool no_quarantine = false) {
        std::string asan;
        if (const char* a = std::getenv("ASAN_OPTIONS"); no_quarantine && a && *a)
            asan = " ASAN_OPTIONS=" + cli_test::quoted(fs::path(std::string(a) + ":quarantine_size_mb=0:thread_local_quarantine_size_kb=0"));
        std::string cmd = "cd " + quoted(dir_) + " && ";
        if (x11) cmd += "xvfb-run -a -n " + std::to_string(100 + getpid() % 800) + " ";
        return cmd + "env FF_VALIDATION=1" + asan + " XDG_RUNTIME_DIR=" + quoted(dir_ / "xdg") + " " +
               quoted(cli_test::app(binary.c_str())) + " " + args + " 2>" + quoted(err) + " >/dev/null";
    }
    static pid_t spawn(const std::string& cmd) {
        pid_t pid = fork();
        if (pid == 0) {
            execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
            _exit(127);
        }
        return pid;
    }
    // The exit status, or -1 if it did not end within `seconds` (then it is killed).
    static int wait_exit(pid_t pid, double seconds) {
        for (double t = 0.0; t < seconds; t += 0.05) {
            int raw = 0;
            if (waitpid(pid, &raw, WNOHANG) == pid) return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        return -1;
    }

    fs::path dir_;
};

double mean_rgb_difference(const FrameImage& a, const FrameImage& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 3; ++c) sum += std::abs(double(a.rgba[i][c]) - double(b.rgba[i][c]));
    return sum / (3.0 * double(a.rgba.size()));
}

// The viewer renders through the same Renderer as filiform-render (on its render thread, at the window's size =
// the scene camera's): the screenshot is the full-quality frame, pixel for pixel filiform-render's (the
// refining frame shown after it is not what screenshots write).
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
    EXPECT_TRUE(a->rgba == b->rgba) << "mean difference " << mean_rgb_difference(*a, *b);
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

// The window never waits for the renderer. A slow full frame (shadow buffers remade every frame at 2048^2) is
// rendered on the render thread while the window keeps redrawing (a viewer that rendered on its input thread
// would redraw 0 times during one); an input during the full frame after the orbit (--interrupt) cancels it at
// a pass boundary, and no frame of the view it left is finished after the input: the next frame on screen
// reflects it, and the run ends on that view's refined frame.
TEST_F(Viewer, PanelKeepsDrawingAndInputCancelsTheFullFrame) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    ViewerRun v = run("filiform-view",
                      "scene.json --shadow-cache off --shadow-res 2048 --frames 6 --orbit 36 --interrupt "
                      "--stats stats.json -q",
                      true);
    ASSERT_EQ(v.status, 0) << v.err;
    nlohmann::json j = nlohmann::json::parse(read_file(dir_ / "stats.json"));
    const auto& frames = j["frames"];
    uint32_t slow = 0;
    for (const auto& f : frames) slow += f["quality"] != "preview";
    ASSERT_GE(slow, 3u);  // the first view, the orbit's end and the interrupt's view
    EXPECT_GT(j["rendering_s"].get<double>(), 0.2);
    // Counted frames: the window's redraws while full or refining frames rendered, against those frames.
    EXPECT_GE(j["ui_redraws_while_rendering"].get<uint32_t>(), 3 * slow) << j.dump(1);
    EXPECT_GE(j["cancelled_frames"].get<uint32_t>(), 1u) << j.dump(1);
    const uint64_t last = j["last_version"];
    const auto& inputs = j["inputs_shown"];
    ASSERT_FALSE(inputs.empty());
    const double interrupt_t = inputs.back()["t_s"];
    EXPECT_EQ(inputs.back()["version"].get<uint64_t>(), last);
    EXPECT_GE(inputs.back()["latency_ms"].get<double>(), 0.0) << "the last input's view was never shown";
    // Rendered after the input (no preview was in flight: the input came during a full frame) means of its view.
    for (const auto& f : frames) {
        if (f["finished_s"].get<double>() > interrupt_t) {
            EXPECT_EQ(f["version"].get<uint64_t>(), last) << "a frame of the view before the input: " << f.dump();
        }
    }
    EXPECT_EQ(frames.back()["version"].get<uint64_t>(), last);
    EXPECT_EQ(frames.back()["quality"], "refined");
    for (const char* key : {"preview_fps", "input_latency_ms", "ui_hz"}) EXPECT_GT(j[key].get<double>(), 0.0) << key;
}

// A hot-reload storm: the scene file is replaced 20 times while the viewer runs, half of the edits bad (a
// truncated file, a field out of range, a missing hair file, an unknown shape). Each bad edit is one error line
// and leaves the last good scene on screen; the run ends on the last good scene (its screenshot is
// filiform-render's frame of it), and resident memory after the last good reload is within 32 MiB of the
// third's (measured here: 1-13 MiB over those seven reloads; a renderer or scene kept per reload would add more).
TEST_F(Viewer, HotReloadStormEndsOnTheLastGoodScene) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth)";
    auto variant = [](int i) {
        std::string text = small_scene;
        auto swap = [&](const std::string& from, const std::string& to) {
            text.replace(text.find(from), from.size(), to);
            return text;
        };
        swap("\"count\": 400", "\"count\": " + std::to_string(300 + 25 * i));
        if (i % 4 != 1 && i % 4 != 2) return text;
        switch ((i / 4 * 2 + (i % 4 == 2)) % 5) {  // two bad edits in every four, of five kinds in turn
            case 0: return text.substr(0, text.size() / 2);
            case 1: return swap("\"fov_y\": 35", "\"fov_y\": 235");
            case 2: return swap("\"generator\": \"scalp\"", "\"file\": \"missing.hair\"");
            case 3: return swap("\"shape\": \"sphere\"", "\"shape\": \"sphear\"");
            default: return swap("\"cone_deg\": 30", "\"cone_deg\": 95");
        }
    };
    const fs::path err = dir_ / "stderr.txt";
    pid_t pid = spawn(command("filiform-view", "scene.json --frames 1 --hold 3 --screenshot view.png --stats stats.json",
                              err, true, true));
    auto count = [&](const std::string& what) {
        std::string text = read_file(err);
        size_t n = 0;
        for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    auto wait_for = [&](auto done) {
        for (double t = 0.0; t < 60.0; t += 0.05) {
            if (done()) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        return false;
    };
    ASSERT_TRUE(wait_for([&] { return count("scene loaded in") == 1; })) << read_file(err);
    int bad = 0, last_good = -1;
    for (int i = 0; i < 20; ++i) {
        const std::string text = variant(i);
        const bool is_bad = i % 4 == 1 || i % 4 == 2;
        bad += is_bad;
        if (!is_bad) last_good = i;
        // Replaced whole, as editors save: written aside, then renamed over the scene file.
        std::ofstream(dir_ / "next.json") << text;
        fs::rename(dir_ / "next.json", dir_ / "scene.json");
        ASSERT_TRUE(wait_for([&] { return count("filiform-view: reloaded") + count("scene not reloaded") == size_t(i + 1); }))
            << "edit " << i << " was not answered:\n" << read_file(err);
    }
    ASSERT_EQ(wait_exit(pid, 120.0), 0) << read_file(err);
    EXPECT_EQ(count("error:"), size_t(bad)) << read_file(err);
    EXPECT_EQ(count("scene not reloaded"), size_t(bad));
    nlohmann::json j = nlohmann::json::parse(read_file(dir_ / "stats.json"));
    std::vector<uint64_t> rss;
    for (const auto& r : j["reloads"])
        if (r["ok"].get<bool>()) rss.push_back(r["rss_kib"]);
    ASSERT_EQ(rss.size(), size_t(20 - bad));
    EXPECT_LT(int64_t(rss.back()) - int64_t(rss[2]), 32 * 1024) << "resident memory grew from " << rss[2] / 1024
                                                               << " MiB to " << rss.back() / 1024 << " MiB";
    std::printf("[ reloads  ] resident memory %llu MiB after the third good reload, %llu MiB after the last\n",
                (unsigned long long)rss[2] / 1024, (unsigned long long)rss.back() / 1024);
    std::ofstream(dir_ / "last_good.json") << variant(last_good);
    ViewerRun r = run("filiform-render", "last_good.json -o render.png -q", false);
    ASSERT_EQ(r.status, 0) << r.err;
    auto a = read_frame(dir_ / "render.png");
    auto b = read_frame(dir_ / "view.png");
    ASSERT_TRUE(a.has_value() && b.has_value());
    EXPECT_TRUE(a->rgba == b->rgba) << "mean difference " << mean_rgb_difference(*a, *b);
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
