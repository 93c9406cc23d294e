// Command-line tests: the real filiform-render binary on bad and good input.
// A bad input must exit non-zero with exactly one stderr line containing "error" that names the file (where
// there is one) and the offending field, and must leave nothing in the output folder: no image, no temporary.
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"

#include "io/image_io.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

using cli_test::quoted;
using test::read_file;
using test::write_file;

fs::path binary() { return cli_test::app("filiform-render"); }

struct CliRun {
    int status = -1;
    std::string err;
    std::vector<std::string> error_lines;  // stderr lines containing "error"
};

// Each test gets its own folder: inputs in in/, the output image goes to out/, which must stay empty on failure.
class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = cli_test::fresh_test_dir("cli");
        fs::create_directories(in());
        fs::create_directories(out());
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    fs::path in() const { return dir_ / "in"; }
    fs::path out() const { return dir_ / "out"; }

    // peak_kib: also the run's peak resident memory (cli_test::system_with_peak).
    CliRun run(const std::string& args, long* peak_kib = nullptr) {
        CliRun r;
        fs::path err = dir_ / "stderr.txt";
        std::string cmd = quoted(binary());
        cmd += ' ';
        cmd += args;
        cmd += " 2> ";
        cmd += quoted(err);
        cmd += " > /dev/null";
        int s = peak_kib ? cli_test::system_with_peak(cmd, peak_kib) : std::system(cmd.c_str());
        r.status = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + (WIFSIGNALED(s) ? WTERMSIG(s) : 0);
        r.err = read_file(err);
        std::istringstream ls(r.err);
        for (std::string line; std::getline(ls, line);)
            if (line.find("error") != std::string::npos) r.error_lines.push_back(line);
        return r;
    }

    // A bad input: non-zero status, one error line naming every `names` substring, nothing written.
    void expect_rejected(const std::string& args, std::initializer_list<std::string> names) {
        CliRun r = run(args + " -q --shadow-res 256 --width 32 --height 24 -o " + quoted(out() / "image.png"));
        EXPECT_NE(r.status, 0) << args;
        EXPECT_LT(r.status, 128) << "killed by a signal: " << args << "\n" << r.err;
        ASSERT_EQ(r.error_lines.size(), 1u) << "stderr:\n" << r.err;
        for (auto& n : names) EXPECT_NE(r.error_lines[0].find(n), std::string::npos) << "'" << n << "' in: " << r.err;
        std::vector<std::string> left;
        for (auto& e : fs::directory_iterator(out())) left.push_back(e.path().filename().string());
        EXPECT_TRUE(left.empty()) << "left in the output folder: " << (left.empty() ? "" : left[0]);
    }

    // A scene file in in/ with the given JSON; returns its quoted path for the command line.
    std::string scene(const std::string& json, const std::string& name = "scene.json") {
        write_file(in() / name, json);
        return quoted(in() / name);
    }

    fs::path dir_;
};

// --- .hair files, written byte by byte (layout in engine/scene/hair_file.h) ---

struct HairBytes {
    std::vector<uint8_t> b;
    void u32(uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i))); }
    void u16(uint16_t v) { b.push_back(uint8_t(v)); b.push_back(uint8_t(v >> 8)); }
    void f32(float f) {
        uint32_t v;
        std::memcpy(&v, &f, 4);
        u32(v);
    }
};

constexpr uint32_t flag_segments = 1, flag_points = 2;

// Header for `hairs` hairs and `points` points with the given flags; default_segments 2.
HairBytes hair_header(uint32_t hairs, uint32_t points, uint32_t flags) {
    HairBytes h;
    for (char c : {'H', 'A', 'I', 'R'}) h.b.push_back(uint8_t(c));
    h.u32(hairs);
    h.u32(points);
    h.u32(flags);
    h.u32(2);          // default_segments
    h.f32(0.01f);      // default_thickness
    h.f32(0.0f);       // default_transparency
    for (int i = 0; i < 3; ++i) h.f32(0.5f);  // default_color
    h.b.resize(128, 0);  // info
    return h;
}

// A valid file: 2 hairs of 2 segments (3 points each) along +Y.
HairBytes valid_hair() {
    HairBytes h = hair_header(2, 6, flag_points);
    for (int s = 0; s < 2; ++s)
        for (int p = 0; p < 3; ++p) {
            h.f32(0.1f * float(s));
            h.f32(1.0f + 0.1f * float(p));
            h.f32(0.0f);
        }
    return h;
}

std::string hair_scene(const std::string& file) {
    return R"({"hair": [{"file": ")" + file + R"(", "thickness": 0.01}]})";
}

// --- scene file errors ---

TEST_F(Cli, MissingSceneFile) { expect_rejected(quoted(in() / "nope.json"), {"nope.json"}); }

TEST_F(Cli, MalformedJson) { expect_rejected(scene("{\"camera\": {\"fov_y\": 40,\n"), {"scene.json", "JSON"}); }

TEST_F(Cli, WrongType) {
    expect_rejected(scene(R"({"camera": {"fov_y": "wide"}})"), {"scene.json", "camera.fov_y"});
}

TEST_F(Cli, HugeNumber) {
    expect_rejected(scene(R"({"camera": {"fov_y": 1e400}})"), {"scene.json", "camera.fov_y"});
}

TEST_F(Cli, NanNumber) {
    // JSON has no NaN literal: a parser that accepted one would have to reject it as a value.
    expect_rejected(scene(R"({"camera": {"fov_y": NaN}})"), {"scene.json"});
}

// --- .hair errors ---

TEST_F(Cli, HairTruncated) {
    HairBytes h = valid_hair();
    h.b.resize(h.b.size() - 7);
    write_file(in() / "cut.hair", h.b);
    expect_rejected(scene(hair_scene("cut.hair")), {"cut.hair", "size"});
}

TEST_F(Cli, HairCountsDoNotMatchSize) {
    // The header claims 4 hairs (12 points) but the file holds the arrays of 2.
    HairBytes h = valid_hair();
    HairBytes head = hair_header(4, 12, flag_points);
    std::copy(head.b.begin(), head.b.end(), h.b.begin());
    write_file(in() / "counts.hair", h.b);
    expect_rejected(scene(hair_scene("counts.hair")), {"counts.hair", "size"});
}

TEST_F(Cli, HairSegmentsOverrunPoints) {
    // Segments array (2 hairs of 2 and 5 segments = 9 points) against 6 points.
    HairBytes h = hair_header(2, 6, flag_points | flag_segments);
    h.u16(2);
    h.u16(5);
    for (int i = 0; i < 18; ++i) h.f32(0.1f * float(i));
    write_file(in() / "overrun.hair", h.b);
    expect_rejected(scene(hair_scene("overrun.hair")), {"overrun.hair", "segments"});
}

TEST_F(Cli, HairNanPoint) {
    HairBytes h = valid_hair();
    float nan = std::nanf("");
    std::memcpy(h.b.data() + 128 + 12 * 4 + 4, &nan, 4);  // points[4].y
    write_file(in() / "nan.hair", h.b);
    expect_rejected(scene(hair_scene("nan.hair")), {"nan.hair", "points[4]"});
}

// --- glTF errors ---

TEST_F(Cli, GltfWithoutTriangles) {
    std::vector<uint8_t> bin;
    for (float f : {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f}) {
        uint8_t b[4];
        std::memcpy(b, &f, 4);
        bin.insert(bin.end(), b, b + 4);
    }
    write_file(in() / "points.bin", bin);
    write_file(in() / "points.gltf", R"({
  "asset": {"version": "2.0"},
  "buffers": [{"byteLength": 36, "uri": "points.bin"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
  "nodes": [{"mesh": 0}],
  "scenes": [{"nodes": [0]}],
  "scene": 0
})");
    expect_rejected(scene(R"({"meshes": [{"file": "points.gltf"}]})"), {"points.gltf", "triangle"});
}

TEST_F(Cli, GltfMissing) {
    expect_rejected(scene(R"({"meshes": [{"file": "absent.gltf"}]})"), {"absent.gltf"});
}

// --- command-line errors ---

TEST_F(Cli, ResolutionOverDeviceLimit) {
    // The later --width wins over expect_rejected's own.
    CliRun r = run("-q --shadow-res 256 --height 24 --width 100000 -o " + quoted(out() / "image.png"));
    EXPECT_NE(r.status, 0);
    ASSERT_EQ(r.error_lines.size(), 1u) << r.err;
    EXPECT_NE(r.error_lines[0].find("width"), std::string::npos) << r.err;
    EXPECT_NE(r.error_lines[0].find("100000"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out()));
}

TEST_F(Cli, UnknownOption) { expect_rejected("--frobnicate", {"--frobnicate"}); }

// The README's synopsis of filiform-render names exactly the options --help lists (-o and -q standing for
// --output and --quiet), so that neither drifts from the parser.
TEST_F(Cli, ReadmeSynopsisListsEveryOption) {
    const fs::path readme_path = test::source_dir() / "README.md";
    FF_REQUIRE_FILE(readme_path);
    const std::string readme = read_file(readme_path);
    const size_t section = readme.find("## filiform-render\n");
    ASSERT_NE(section, std::string::npos);
    const size_t open = readme.find("```\n", section), close = readme.find("```", open + 4);
    ASSERT_NE(close, std::string::npos);
    const std::string synopsis = readme.substr(open + 4, close - open - 4);
    auto flags = [](const std::string& text) {
        std::set<std::string> out;
        for (size_t i = text.find("-"); i != std::string::npos; i = text.find("-", i + 1)) {
            if (i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '-')) continue;
            size_t j = i + 1;
            if (j < text.size() && text[j] == '-') ++j;
            const size_t start = j;
            while (j < text.size() && (std::islower(static_cast<unsigned char>(text[j])) || text[j] == '-')) ++j;
            if (j == start) continue;
            std::string f = text.substr(i, j - i);
            if (f == "-o") f = "--output";
            if (f == "-q") f = "--quiet";
            if (f == "-h") f = "--help";
            out.insert(f);
        }
        return out;
    };
    ASSERT_EQ(std::system((quoted(binary()) + " --help > " + quoted(dir_ / "help.txt")).c_str()), 0);
    std::set<std::string> from_help = flags(read_file(dir_ / "help.txt")), from_readme = flags(synopsis);
    from_help.insert("--help");  // the synopsis need not list --help
    from_readme.insert("--help");
    std::string missing, extra;
    for (auto& f : from_help)
        if (!from_readme.count(f)) missing += " " + f;
    for (auto& f : from_readme)
        if (!from_help.count(f)) extra += " " + f;
    EXPECT_TRUE(missing.empty()) << "in --help but not in the README's synopsis:" << missing;
    EXPECT_TRUE(extra.empty()) << "in the README's synopsis but not in --help:" << extra;
}

// Both apps parse the render settings from one table: every setting flag of filiform-render's --help is in
// filiform-view's, and a value one app refuses the other refuses with the same message.
TEST_F(Cli, BothAppsTakeTheSameSettings) {
    auto long_flags = [](const std::string& text) {
        std::set<std::string> out;
        for (size_t i = text.find("  --"); i != std::string::npos; i = text.find("  --", i + 1)) {
            size_t j = i + 2;
            while (j < text.size() && (std::islower(static_cast<unsigned char>(text[j])) || text[j] == '-')) ++j;
            out.insert(text.substr(i + 2, j - i - 2));
        }
        return out;
    };
    const fs::path view = cli_test::app("filiform-view");
    ASSERT_EQ(std::system((quoted(binary()) + " --help > " + quoted(dir_ / "render.txt")).c_str()), 0);
    ASSERT_EQ(std::system((quoted(view) + " --help > " + quoted(dir_ / "view.txt")).c_str()), 0);
    const std::set<std::string> render = long_flags(read_file(dir_ / "render.txt")),
                                viewer = long_flags(read_file(dir_ / "view.txt"));
    // The apps' own: filiform-render's output, timing and sequences, filiform-view's scripted mode.
    const std::set<std::string> render_only = {"--output",        "--width",       "--height", "--frames",
                                               "--stats",         "--frame-range", "--deep",   "--aovs",
                                               "--skip-existing", "--slurm-array"};
    for (const std::string& f : render) {
        if (!render_only.count(f)) EXPECT_TRUE(viewer.count(f)) << f << " is in filiform-render --help only";
    }
    EXPECT_TRUE(viewer.count("--screenshot") && viewer.count("--orbit"));
    for (const char* bad : {"--pcf 40", "--spp 5", "--lod-px 0", "--visibility z", "--dom-growth 0.5"}) {
        const std::string r = " " + std::string(bad) + " 2> " + quoted(dir_ / "err.txt");
        EXPECT_NE(std::system((quoted(binary()) + r).c_str()), 0) << bad;
        std::string from_render = read_file(dir_ / "err.txt");
        EXPECT_NE(std::system((quoted(view) + r).c_str()), 0) << bad;
        std::string from_view = read_file(dir_ / "err.txt");
        const std::string tail = from_render.substr(from_render.find("error: "));
        EXPECT_NE(from_view.find(tail), std::string::npos) << bad << ": " << from_render << " vs " << from_view;
    }
}

// Found by the option fuzzer: an empty file name was taken for -o, and an empty --stats meant no stats.
TEST_F(Cli, EmptyFileNamesRefused) {
    expect_rejected("--stats ''", {"--stats: expects a file name"});
    CliRun r = run("-q --width 32 --height 24 --shadow-res 256 -o ''");
    EXPECT_EQ(r.status, 2);
    ASSERT_EQ(r.error_lines.size(), 1u) << r.err;
    EXPECT_NE(r.error_lines[0].find("-o: expects a file name"), std::string::npos) << r.err;
}

// Deep-opacity settings out of range: one line naming the setting, no output.
TEST_F(Cli, BadDeepOpacitySettings) {
    expect_rejected("--hair-shadows dom --dom-res 99999", {"dom-res"});
    expect_rejected("--hair-shadows dom --dom-pcf 40", {"dom-pcf"});
    expect_rejected("--hair-shadows dom --dom-growth 0.5", {"--dom-growth"});
    expect_rejected("--hair-shadows dom --dom-layers 99", {"dom-layers"});
}

// --- hostile input (issue 14) ---

TEST_F(Cli, SceneFileThatIsADeviceOrFifo) {
    expect_rejected("/dev/zero", {"/dev/zero", "a character device, not a regular file"});
    fs::path fifo = in() / "pipe.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    expect_rejected(quoted(fifo), {"pipe.json", "a FIFO, not a regular file"});
}

TEST_F(Cli, EscapeSequencesInValuesStayOnOneLine) {
    expect_rejected(scene("{\"lights\": [{\"type\": \"spot\\n\\u001b[2Jgone\"}]}"),
                    {"scene.json", "lights[0].type", "\\n\\x1b[2Jgone"});
    EXPECT_EQ(read_file(dir_ / "stderr.txt").find('\x1b'), std::string::npos);
}

TEST_F(Cli, GeneratorPointTotalOverTheLimit) {
    expect_rejected(scene(R"({"hair": [{"generator": "grass", "count": 10000000, "segments": 400}]})"),
                    {"scene.json", "hair[0].count", "exceeds the limit"});
}

// Limits found after parsing name where the value came from: the scene file and its field, or the flag.
TEST_F(Cli, LightCountNamesTheSceneFile) {
    std::string lights;
    for (int i = 0; i < 9; ++i) lights += std::string(i ? "," : "") + R"({"type": "directional", "direction": [0, -1, 0]})";
    expect_rejected(scene(R"({"lights": [)" + lights + "]}"), {"scene.json", "lights", "9 lights, at most 8"});
}

TEST_F(Cli, ImageSizeNamesTheFlagOrTheField) {
    // The sizes come after expect_rejected's defaults would, so run() is used directly. The device allows
    // 16384 per side (lavapipe and NVIDIA).
    auto rejected = [&](const std::string& args, const std::string& name) {
        CliRun r = run("-q --shadow-res 256 " + args + " -o " + quoted(out() / "image.png"));
        EXPECT_NE(r.status, 0) << args;
        ASSERT_EQ(r.error_lines.size(), 1u) << r.err;
        EXPECT_NE(r.error_lines[0].find(name), std::string::npos) << "'" << name << "' in: " << r.err;
        EXPECT_TRUE(fs::is_empty(out()));
    };
    rejected("--width 70000 --height 24", "--width: 70000 exceeds the device limit");
    rejected("--width 32 --height 70000", "--height: 70000 exceeds the device limit");
    // Both sides within the limit, the pixels not: the flags or the fields that set them are named.
    rejected("--width 16000 --height 16000", "--width and --height: 16000x16000 needs");
    rejected(scene(R"({"camera": {"width": 16000, "height": 16000}})"),
             "scene.json: camera.width and camera.height: 16000x16000 needs");
}

TEST_F(Cli, HairOverTheDeviceBudgetNamesTheEntry) {
    // 1M blades x 32 points: within the parser's 2^25-point limit, over lavapipe's 128 MiB buffer (8M points).
    expect_rejected(scene(R"({"hair": [{"generator": "scalp", "count": 10},
                                       {"generator": "grass", "count": 1000000, "segments": 31}]})"),
                    {"scene.json: hair:", "points need", "hair[1] (grass), has 32000000"});
}

// Soak: `--frames 300` of a small scene, the shadow buffers remade every frame, peaks at the resident memory of
// Soak: 300 frames of a small scene (shadow buffers remade every frame) peak at the resident memory that 30 do:
// each run's peak is its own process tree's (cli_test::system_with_peak), so a leak of 30 KiB a frame would show
// as 8 MiB.
TEST_F(Cli, ManyFramesHoldMemoryFlat) {
    const std::string args =
        " " + scene(R"({"camera": {"eye": [0, 0.2, 2], "target": [0, 0, 0], "width": 48, "height": 32},
                       "lights": [{"type": "directional", "direction": [-0.5, -1, -0.3]}],
                       "meshes": [{"shape": "sphere", "radius": 0.3, "subdivisions": 12}],
                       "hair": [{"generator": "scalp", "count": 300, "segments": 6, "length": 0.3}]})") +
        " -q --shadow-res 256 --shadow-cache off -o " + quoted(out() / "image.png");
    long short_peak = 0, long_peak = 0;
    ASSERT_EQ(run("--frames 30" + args, &short_peak).status, 0);
    CliRun r = run("--frames 300" + args, &long_peak);
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_GT(short_peak, 0);
    EXPECT_LT(long_peak - short_peak, 8 * 1024) << "peak resident memory " << short_peak / 1024
                                                << " MiB after 30 frames, " << long_peak / 1024 << " MiB after 300";
    std::printf("[ soak     ] filiform-render peak resident memory: %ld MiB after 30 frames, %ld MiB after 300\n",
                short_peak / 1024, long_peak / 1024);
}

// A --stats path that cannot be written is found before rendering, and no image is left behind.
TEST_F(Cli, StatsPathCheckedBeforeRendering) {
    expect_rejected("--stats " + quoted(out() / "missing" / "stats.json"), {"--stats", "does not exist"});
    expect_rejected("--stats " + quoted(out()), {"--stats", "a folder"});
    expect_rejected("--stats /proc/stats.json", {"--stats", "/proc"});
    expect_rejected("--stats " + quoted(out() / "image.png"), {"--stats", "--output"});
}

TEST_F(Cli, OutputPathCheckedBeforeRendering) {
    CliRun r = run("-q -o " + quoted(out() / "missing" / "image.png"));
    EXPECT_EQ(r.status, 1);
    ASSERT_EQ(r.error_lines.size(), 1u) << r.err;
    EXPECT_NE(r.error_lines[0].find("--output"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out()));
}

// 251 characters + ".png" is the longest legal name; its temporary name must not be longer than the limit.
TEST_F(Cli, LongestLegalOutputName) {
    fs::path png = out() / (std::string(251, 'n') + ".png");
    fs::path stats = out() / (std::string(250, 's') + ".json");
    CliRun r = run("-q --width 32 --height 24 --shadow-res 256 --no-hair -o " + quoted(png) + " --stats " +
                   quoted(stats));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(png));
    EXPECT_TRUE(fs::is_regular_file(stats));
    size_t n = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(out())) ++n;
    EXPECT_EQ(n, 2u);  // no temporaries
}

// The stats file: per-pass times that add up to the frame's device time, and the start-up in order: each step's
// time is positive, and process start to the first image covers every step and the first frame.
TEST_F(Cli, StatsReportFramesAndStartUp) {
    fs::path stats = out() / "stats.json";
    CliRun r = run("-q --width 64 --height 48 --shadow-res 256 --frames 2 -o " + quoted(out() / "a.png") + " --stats " +
                   quoted(stats));
    ASSERT_EQ(r.status, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(read_file(stats));
    double sum = 0.0;
    for (auto& [name, ms] : j["passes_ms"].items()) {
        EXPECT_GE(ms.get<double>(), 0.0) << name;
        sum += ms.get<double>();
    }
    EXPECT_NEAR(sum, j["gpu_ms"].get<double>(), 1e-6 * sum + 1e-9);
    EXPECT_TRUE(j["passes_ms"].contains("strands.shade")) << j.dump();
    const nlohmann::json& s = j["startup_ms"];
    double steps = 0.0;
    for (const char* k : {"scene_file", "device", "geometry", "upload_and_pipelines", "first_frame"}) {
        ASSERT_TRUE(s.contains(k)) << k << " in " << s.dump();
        EXPECT_GT(s[k].get<double>(), 0.0) << k;
        steps += s[k].get<double>();
    }
    EXPECT_GE(s["to_first_image"].get<double>(), steps) << s.dump();
    EXPECT_EQ(j["width"], 64);
    EXPECT_EQ(j["segments"].get<uint64_t>() > 0, true);
}

// --- good runs ---

TEST_F(Cli, DefaultScenePng) {
    fs::path png = out() / "default.png";
    CliRun r = run("-q --width 64 --height 48 --shadow-res 256 -o " + quoted(png));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.error_lines.empty()) << r.err;
    auto img = read_frame(png);
    ASSERT_TRUE(img.has_value()) << img.error().message;
    EXPECT_EQ(img->width, 64u);
    EXPECT_EQ(img->height, 48u);
    EXPECT_TRUE(img->depth.empty());
    // Only the image: the temporary it was written under is gone.
    size_t n = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(out())) ++n;
    EXPECT_EQ(n, 1u);
}

TEST_F(Cli, DefaultSceneExrHasDepth) {
    fs::path exr = out() / "default.exr";
    CliRun r = run("-q --width 64 --height 48 --shadow-res 256 -o " + quoted(exr));
    ASSERT_EQ(r.status, 0) << r.err;
    auto img = read_frame(exr);
    ASSERT_TRUE(img.has_value()) << img.error().message;
    EXPECT_EQ(img->width, 64u);
    EXPECT_EQ(img->height, 48u);
    ASSERT_EQ(img->depth.size(), 64u * 48u);
    // The default scene has a ground plane: some pixels hit something at a finite distance.
    size_t finite = 0;
    for (float d : img->depth) finite += std::isfinite(d) && d > 0.0f;
    EXPECT_GT(finite, 0u);
}

}  // namespace
}  // namespace ff
