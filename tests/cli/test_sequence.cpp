// Sequences (filiform-render --frame-range, --skip-existing, --slurm-array; scene/animation.h): every frame of
// a range is the frame rendered alone, an animated input changes what is rendered, a failed frame leaves no
// file while the others are written, a re-run resumes, and a Slurm array's tasks split the range into
// contiguous, ordered chunks that cover it once.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cli_support.h"

#include "io/deep_image.h"
#include "io/image_io.h"
#include "scene/hair_file.h"
#include "sequence.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using cli_test::quoted;
using test::read_file;

// A sphere and a strand file per frame under a spot light whose intensity is keyed, on a turntable of 4 frames.
const char* sequence_scene = R"({
  "camera": {"eye": [0, 0.3, 1.6], "target": [0, 0.1, 0], "fov_y": 40, "width": 64, "height": 48,
             "turntable": {"frames": 4, "axis": [0, 1, 0], "center": [0, 0, 0]}},
  "background": [0.5, 0.55, 0.6, 1],
  "lights": [{"type": "spot", "position": [0.6, 1.8, 0.9], "direction": [-0.6, -1.8, -0.9], "cone_deg": 35,
              "keys": [{"frame": 1, "intensity": 1.0}, {"frame": 5, "intensity": 0.4}]}],
  "meshes": [{"shape": "sphere", "radius": 0.25, "subdivisions": 16, "translate": [0.3, 0.1, 0]},
             {"shape": "plane", "size": [3, 3], "translate": [0, -0.2, 0]}],
  "hair": [{"file": "groom.%03d.hair", "thickness": 0.01, "diffuse": [0.4, 0.25, 0.1]}] })";

class Sequence : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = cli_test::fresh_test_dir("seq");
        std::ofstream(dir_ / "shot.json") << sequence_scene;
        for (int f : {1, 2, 3, 4, 6}) write_groom(f);  // frame 5 is missing
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    // 30 strands swaying with the frame; 45 at frame 4 (a strand count that changes within the sequence).
    void write_groom(int frame) {
        HairFile h;
        for (int k = 0; k < (frame == 4 ? 45 : 30); ++k) {
            const float x = -0.4f + 0.025f * float(k), lean = 0.05f * float(frame);
            for (int p = 0; p <= 4; ++p)
                h.strands.points.push_back({x + lean * float(p) / 4.0f, -0.2f + 0.1f * float(p), 0.1f + 0.02f * float(k % 5)});
            h.strands.first.push_back(uint32_t(h.strands.points.size()));
        }
        char name[32];
        std::snprintf(name, sizeof name, "groom.%03d.hair", frame);
        auto ok = write_hair_file(dir_ / name, h);
        ASSERT_TRUE(ok.has_value()) << ok.error().message;
    }
    struct Run {
        int status = -1;
        std::string err;
    };
    Run render(const std::string& args, const std::string& env = "") {
        const fs::path err = dir_ / "stderr.txt";
        std::string cmd = "cd " + quoted(dir_) + " && env FF_VALIDATION=1 " + env + " " +
                          quoted(cli_test::app("filiform-render")) + " shot.json " + args + " 2>" + quoted(err);
        int raw = std::system(cmd.c_str());
        return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_file(err)};
    }
    FrameImage frame(const std::string& name) {
        auto f = read_frame(dir_ / name);
        EXPECT_TRUE(f.has_value()) << name << ": " << (f ? "" : f.error().message);
        return f ? *f : FrameImage{};
    }
    fs::path dir_;
};

// Frames 1-4 in one run: each equal, pixel for pixel, to the frame rendered on its own (the caches reused
// between frames change nothing), and each different from the one before (camera, light and strands move);
// frame 5's strand file is missing: an error naming the frame and the resolved file, no file, frames 4 and 6
// written anyway, exit status 1 and a summary naming frame 5.
TEST_F(Sequence, RangeEqualsSingleFramesAndAFailedFrameLeavesNoFile) {
    Run all = render("--frame-range 1-6 -o out.%04d.png");
    EXPECT_EQ(all.status, 1) << all.err;
    EXPECT_NE(all.err.find("error: frame 5 [5/6]: "), std::string::npos) << all.err;
    EXPECT_NE(all.err.find("groom.005.hair"), std::string::npos) << all.err;
    EXPECT_NE(all.err.find("failed frame(s): 5\n"), std::string::npos) << all.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.0005.png"));
    for (const fs::directory_entry& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    FrameImage previous;
    for (int f : {1, 2, 3, 4, 6}) {
        SCOPED_TRACE("frame " + std::to_string(f));
        char name[32];
        std::snprintf(name, sizeof name, "out.%04d.png", f);
        Run one = render("--frame-range " + std::to_string(f) + " -o alone.png -q");
        ASSERT_EQ(one.status, 0) << one.err;
        FrameImage a = frame(name), b = frame("alone.png");
        ASSERT_EQ(a.rgba.size(), 64u * 48u);
        EXPECT_TRUE(a.rgba == b.rgba) << "the sequence's frame differs from the frame rendered alone";
        if (!previous.rgba.empty()) {
            EXPECT_FALSE(a.rgba == previous.rgba) << "nothing moved";
        }
        previous = a;
    }
}

// A re-queued run resumes: with --skip-existing only the frame whose file is gone is rendered again, the others'
// files are left as they are.
TEST_F(Sequence, SkipExistingResumes) {
    ASSERT_EQ(render("--frame-range 1-4 -o out.%02d.png -q").status, 0);
    const auto before = fs::last_write_time(dir_ / "out.01.png");
    fs::remove(dir_ / "out.03.png");
    Run again = render("--frame-range 1-4 -o out.%02d.png --skip-existing");
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_NE(again.err.find("1 frame(s) rendered, 3 skipped, 0 failed"), std::string::npos) << again.err;
    EXPECT_TRUE(fs::exists(dir_ / "out.03.png"));
    EXPECT_EQ(fs::last_write_time(dir_ / "out.01.png"), before);
}

// The command line's contract: a range of several frames needs an output pattern, --skip-existing and
// --slurm-array need a range, and --slurm-array outside an array job says so. Each is one error line.
TEST_F(Sequence, MisuseIsOneErrorLine) {
    struct Case {
        std::string args, env, expected;
        int status;
    } cases[] = {
        {"--frame-range 1-3 -o out.png", "", "--output: \"out.png\" has no frame pattern for a range of 3 frames", 1},
        {"--frame-range 3-1 -o out.%d.png", "", "--frame-range: expects A-B, A-B:STEP or scene[:STEP]", 2},
        {"--frame-range 1-4:0 -o out.%d.png", "", "--frame-range: expects A-B, A-B:STEP or scene[:STEP]", 2},
        {"--skip-existing -o out.png", "", "--skip-existing: needs --frame-range A-B", 2},
        {"--frame-range 1-4 --slurm-array -o out.%d.png", "",
         "--slurm-array: not inside a Slurm job array (SLURM_ARRAY_TASK_ID is not set", 1},
        {"--frame-range 1-4 --slurm-array -o out.%d.png", "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=0 "
         "SLURM_ARRAY_TASK_MAX=3", "--slurm-array: SLURM_ARRAY_TASK_ID 7 is not one of the array's tasks", 1},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        Run r = render(c.args + " -q", c.env);
        EXPECT_EQ(r.status, c.status) << r.err;
        EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

// The second task of a 3-task array over frames 1-4 (chunks 1-2, 3, 4) renders frame 3, and only it.
TEST_F(Sequence, SlurmTaskRendersItsChunk) {
    Run r = render("--frame-range 1-4 --slurm-array -o out.%d.png -q",
                   "SLURM_ARRAY_TASK_ID=11 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_MAX=12");
    ASSERT_EQ(r.status, 0) << r.err;
    for (int f = 1; f <= 4; ++f) EXPECT_EQ(fs::exists(dir_ / ("out." + std::to_string(f) + ".png")), f == 3) << f;
}

// --frame-range scene: the scene's own range (here its light keys, 1-5, reach past its 4-frame turntable); a scene
// without keys or turntable has none, which is one error line.
TEST_F(Sequence, SceneRange) {
    write_groom(5);
    Run r = render("--frame-range scene -o s.%d.png");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("frames 1-5 (the scene's own)"), std::string::npos) << r.err;
    for (int f = 0; f <= 6; ++f) EXPECT_EQ(fs::exists(dir_ / ("s." + std::to_string(f) + ".png")), f >= 1 && f <= 5) << f;
    std::ofstream(dir_ / "still.json") << R"({"camera": {"width": 16, "height": 16}})";
    const std::string cmd = "cd " + quoted(dir_) + " && " + quoted(cli_test::app("filiform-render")) +
                            " still.json --frame-range scene -o t.%d.png -q 2> err.txt";
    EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 1);
    const std::string err = read_file(dir_ / "err.txt");
    EXPECT_EQ(err, "filiform-render: error: --frame-range scene: still.json has no camera or light keys and no "
                   "turntable to take a range from (give A-B)\n");
}

// The split itself: contiguous chunks in task order, sizes differing by at most one (earlier tasks longer),
// covering the range once; from MIN/MAX, from COUNT, with a STEP, and more tasks than frames.
TEST(SlurmArray, ChunksCoverTheRangeInOrder) {
    auto chunks = [](const std::vector<int64_t>& frames, std::map<std::string, std::string> env, int64_t tasks,
                     int64_t first_id, int64_t step) {
        std::vector<std::vector<int64_t>> out;
        for (int64_t t = 0; t < tasks; ++t) {
            env["SLURM_ARRAY_TASK_ID"] = std::to_string(first_id + t * step);
            auto c = slurm_array_chunk(frames, [&](const char* name) -> const char* {
                auto it = env.find(name);
                return it == env.end() ? nullptr : it->second.c_str();
            });
            EXPECT_TRUE(c.has_value()) << (c ? "" : c.error().message);
            out.push_back(c ? *c : std::vector<int64_t>{});
        }
        return out;
    };
    FrameRange shot{1, 240, 1};
    auto a = chunks(shot.frames(), {{"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "23"}}, 24, 0, 1);
    std::vector<int64_t> joined;
    for (auto& c : a) {
        EXPECT_EQ(c.size(), 10u);
        joined.insert(joined.end(), c.begin(), c.end());
    }
    EXPECT_EQ(joined, shot.frames());
    auto b = chunks(FrameRange{0, 18, 2}.frames(), {{"SLURM_ARRAY_TASK_MIN", "5"}, {"SLURM_ARRAY_TASK_COUNT", "4"}},
                    4, 5, 1);
    EXPECT_EQ(b, (std::vector<std::vector<int64_t>>{{0, 2, 4}, {6, 8, 10}, {12, 14}, {16, 18}}));
    auto c = chunks(FrameRange{1, 2, 1}.frames(),
                    {{"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "6"}, {"SLURM_ARRAY_TASK_STEP", "2"}}, 4, 0,
                    2);
    EXPECT_EQ(c, (std::vector<std::vector<int64_t>>{{1}, {2}, {}, {}}));

    auto env_of = [](std::map<std::string, std::string> env) {
        return [env](const char* name) -> const char* {
            auto it = env.find(name);
            return it == env.end() ? nullptr : it->second.c_str();
        };
    };
    auto bad = slurm_array_chunk(shot.frames(), env_of({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_MIN", "0"},
                                                         {"SLURM_ARRAY_TASK_MAX", "3"}}));
    ASSERT_FALSE(bad.has_value());
    EXPECT_EQ(bad.error().message, "--slurm-array: SLURM_ARRAY_TASK_ID: expected a non-negative integer, got \"x\"");
    auto no_max = slurm_array_chunk(shot.frames(), env_of({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "0"}}));
    ASSERT_FALSE(no_max.has_value());
    EXPECT_NE(no_max.error().message.find("SLURM_ARRAY_TASK_MAX"), std::string::npos);
}

TEST(FrameRangeOption, Forms) {
    FrameRange r;
    EXPECT_FALSE(parse_frame_range("7", r));
    EXPECT_EQ(r.frames(), (std::vector<int64_t>{7}));
    EXPECT_FALSE(parse_frame_range("1-10:4", r));
    EXPECT_EQ(r.frames(), (std::vector<int64_t>{1, 5, 9}));
    EXPECT_FALSE(parse_frame_range("scene:3", r));
    EXPECT_TRUE(r.from_scene);
    EXPECT_EQ(r.step, 3);
    for (const char* bad : {"", "-3", "1-", "a-b", "5-2", "1-2:0", "1-2:x", "0-99999999", "1-2-3", "scenes", "scene:0"})
        EXPECT_TRUE(parse_frame_range(bad, r)) << bad;
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// --deep: the deep EXR holds, per pixel, samples sorted front to back with finite Z <= ZBack and alpha in [0, 1]:
// at most max-per-pixel strand fragments plus one merged tail, the hairless surface and the background; flattened
// (our own "over" and OpenImageIO's deep flatten) it is the flat EXR of the same frame to 1e-3. And --aovs' layers
// compose to the frame.
TEST_F(Sequence, DeepFlattensToTheFlatFrame) {
    // --deep renders with the lists (their fragments are its samples): the flat frame to compare is theirs.
    ASSERT_EQ(render("--frame-range 1 --max-per-pixel 2 --lod off --visibility lists -o flat.exr -q").status, 0);
    Run deep = render("--frame-range 1 --max-per-pixel 2 --lod off --deep -o deep.exr -q");
    ASSERT_EQ(deep.status, 0) << deep.err;
    auto d = read_deep(dir_ / "deep.exr");
    ASSERT_TRUE(d.has_value()) << d.error().message;
    FrameImage flat = frame("flat.exr");
    ASSERT_EQ(d->pixel_count(), flat.rgba.size());
    size_t most = 0, with_hair = 0;
    for (size_t p = 0; p < d->pixel_count(); ++p) {
        const uint32_t n = d->first[p + 1] - d->first[p];
        most = std::max<size_t>(most, n);
        with_hair += n > 2;
        for (uint32_t s = d->first[p]; s < d->first[p + 1]; ++s) {
            const DeepSample& x = d->samples[s];
            ASSERT_TRUE(std::isfinite(x.z) && std::isfinite(x.zback) && x.z <= x.zback) << "pixel " << p;
            ASSERT_TRUE(x.rgba.a >= 0.0f && x.rgba.a <= 1.0f) << "pixel " << p;
            for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(x.rgba[c]));
            if (s > d->first[p]) {
                ASSERT_LE(d->samples[s - 1].z, x.z) << "pixel " << p << " not sorted";
            }
        }
    }
    EXPECT_GT(with_hair, 50u) << "pixels with strand samples";
    EXPECT_LE(most, 2u + 1u + 2u);  // fragments, the merged tail, surface, background
    EXPECT_EQ(most, 5u) << "no pixel had more fragments than the limit: the tail is not exercised";
    FrameImage ours = flatten(*d);
    float worst = 0.0f;
    for (size_t p = 0; p < flat.rgba.size(); ++p)
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(ours.rgba[p][c] - flat.rgba[p][c]));
    EXPECT_LT(worst, 1e-3f);
    if (std::system("command -v oiiotool >/dev/null 2>&1") == 0) {
        const std::string cmd = "cd " + quoted(dir_) + " && oiiotool deep.exr --flatten --ch R,G,B,A -o oiio.exr";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
        FrameImage theirs = frame("oiio.exr");
        ASSERT_EQ(theirs.rgba.size(), flat.rgba.size());
        float worst_oiio = 0.0f;
        for (size_t p = 0; p < flat.rgba.size(); ++p)
            for (int c = 0; c < 4; ++c) worst_oiio = std::max(worst_oiio, std::abs(theirs.rgba[p][c] - flat.rgba[p][c]));
        EXPECT_LT(worst_oiio, 1e-3f);
    }
    // --aovs: the flat frame's "hair" and "hairless" layers; the frame is the one over the other.
    Run tiles = render("--frame-range 1 --visibility mask --deep -o deep_mask.exr -q");
    EXPECT_EQ(tiles.status, 1);
    EXPECT_NE(tiles.err.find("--deep, --aovs: need the per-pixel fragment lists (--visibility lists"), std::string::npos)
        << tiles.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "deep_mask.exr"));
    Run aovs = render("--frame-range 1 --max-per-pixel 2 --lod off --aovs -o aovs.exr -q");
    ASSERT_EQ(aovs.status, 0) << aovs.err;
    if (std::system("command -v oiiotool >/dev/null 2>&1") == 0) {
        for (const char* layer : {"hair", "hairless"}) {
            const std::string l = layer;
            const std::string cmd = "cd " + quoted(dir_) + " && oiiotool aovs.exr --ch " + l + ".R," + l + ".G," + l +
                                    ".B," + l + ".A --chnames R,G,B,A -o " + l + ".exr";
            ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        }
        FrameImage main = frame("aovs.exr"), hair = frame("hair.exr"), hairless = frame("hairless.exr");
        ASSERT_EQ(hair.rgba.size(), main.rgba.size());
        ASSERT_EQ(hairless.rgba.size(), main.rgba.size());
        float worst_over = 0.0f;
        size_t hair_pixels = 0;
        for (size_t p = 0; p < main.rgba.size(); ++p) {
            const glm::vec4 over = hair.rgba[p] + (1.0f - hair.rgba[p].a) * hairless.rgba[p];
            for (int c = 0; c < 4; ++c) worst_over = std::max(worst_over, std::abs(over[c] - main.rgba[p][c]));
            hair_pixels += hair.rgba[p].a > 0.0f;
            EXPECT_LE(hair.rgba[p].a, 1.0f);
            EXPECT_NEAR(hairless.rgba[p].a, 1.0f, 1e-6f);  // the background is opaque
        }
        EXPECT_LT(worst_over, 1e-5f);
        EXPECT_GT(hair_pixels, 50u);
        EXPECT_LT(hair_pixels, main.rgba.size() / 2);
    }

    Run png = render("--frame-range 2 --deep -o deep.png -q");
    EXPECT_EQ(png.status, 2);
    EXPECT_NE(png.err.find("--deep: writes an OpenEXR deep image: -o must end in .exr"), std::string::npos) << png.err;
}

}  // namespace
}  // namespace ff
