// Frame output: sRGB, straight vs premultiplied alpha, EXR exactness with Z, atomic writes.
#include "io/image_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <unistd.h>

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

FrameImage make_frame(uint32_t w, uint32_t h) {
    FrameImage f;
    f.width = w;
    f.height = h;
    f.rgba.resize(size_t(w) * h);
    f.depth.resize(size_t(w) * h);
    return f;
}

// The raw 8-bit RGBA of a PNG, as stored (straight alpha, sRGB-encoded).
std::vector<uint8_t> raw_png(const fs::path& p, int& w, int& h) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p.string(), &config);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return {};
    w = in->spec().width;
    h = in->spec().height;
    EXPECT_EQ(in->spec().nchannels, 4);
    std::vector<uint8_t> px(size_t(w) * h * 4);
    EXPECT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data()));
    return px;
}

TEST(Srgb, MatchesTheStandardCurve) {
    EXPECT_FLOAT_EQ(srgb_encode(0.0f), 0.0f);
    EXPECT_NEAR(srgb_encode(1.0f), 1.0f, 1e-6f);
    EXPECT_NEAR(srgb_encode(0.5f), 0.735357f, 1e-5f);   // a 2.2 gamma would give 0.7297
    EXPECT_NEAR(srgb_encode(0.001f), 0.01292f, 1e-6f);  // linear toe
    EXPECT_NEAR(srgb_decode(0.5f), 0.214041f, 1e-5f);
    EXPECT_NEAR(srgb_decode(0.04045f), 0.0031308f, 1e-6f);
    for (int i = 0; i <= 1000; ++i) {
        float x = float(i) / 1000.0f;
        EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 2e-6f);
    }
}

TEST(ImageIo, PngRoundTripWithinOneStep) {
    TempDir dir;
    FrameImage f = make_frame(37, 23);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (auto& p : f.rgba) p = glm::vec4(u(rng), u(rng), u(rng), 1.0f);
    fs::path path = dir.path() / "a.png";
    ASSERT_TRUE(write_frame(path, f));
    auto r = read_frame(path);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->width, 37u);
    ASSERT_EQ(r->height, 23u);
    EXPECT_TRUE(r->depth.empty());
    for (size_t i = 0; i < f.rgba.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(srgb_encode(r->rgba[i][k]), srgb_encode(f.rgba[i][k]), 0.5f / 255.0f + 1e-5f) << i;
        ASSERT_FLOAT_EQ(r->rgba[i].a, 1.0f);
    }
    EXPECT_EQ(dir.entries(), 1u);  // no temporary left over
}

TEST(ImageIo, PngStoresStraightAlpha) {
    TempDir dir;
    FrameImage f = make_frame(4, 1);
    f.rgba[0] = {0.5f, 0.0f, 0.0f, 0.5f};    // half-covered pure red
    f.rgba[1] = {0.25f, 0.1f, 0.0f, 0.25f};  // quarter-covered (1, 0.4, 0)
    f.rgba[2] = {0.0f, 0.0f, 0.0f, 0.0f};    // empty
    f.rgba[3] = {2.0f, -1.0f, 0.5f, 1.0f};   // out of range: clamped
    fs::path path = dir.path() / "alpha.png";
    ASSERT_TRUE(write_frame(path, f));
    int w = 0, h = 0;
    std::vector<uint8_t> px = raw_png(path, w, h);
    ASSERT_EQ(px.size(), 16u);
    EXPECT_EQ((std::vector<uint8_t>(px.begin(), px.begin() + 4)), (std::vector<uint8_t>{255, 0, 0, 128}));
    EXPECT_EQ(px[4], 255);
    EXPECT_EQ(px[5], uint8_t(std::lround(srgb_encode(0.4f) * 255.0f)));
    EXPECT_EQ(px[6], 0);
    EXPECT_EQ(px[7], 64);
    EXPECT_EQ((std::vector<uint8_t>(px.begin() + 8, px.begin() + 12)), (std::vector<uint8_t>{0, 0, 0, 0}));
    EXPECT_EQ((std::vector<uint8_t>(px.begin() + 12, px.end())),
              (std::vector<uint8_t>{255, 0, uint8_t(std::lround(srgb_encode(0.5f) * 255.0f)), 255}));

    // Reading back premultiplies again, in linear.
    auto r = read_frame(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(r->rgba[0].r, 128.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(r->rgba[0].a, 128.0f / 255.0f, 1e-6f);
    EXPECT_EQ(r->rgba[0].g, 0.0f);
    EXPECT_NEAR(r->rgba[1].g, 0.1f, 0.003f);
    EXPECT_EQ(r->rgba[2], glm::vec4(0.0f));
}

TEST(ImageIo, RowZeroIsTheTop) {
    TempDir dir;
    FrameImage f = make_frame(1, 2);
    f.rgba[0] = {1, 0, 0, 1};
    f.rgba[1] = {0, 0, 1, 1};
    fs::path path = dir.path() / "rows.png";
    ASSERT_TRUE(write_frame(path, f));
    int w = 0, h = 0;
    std::vector<uint8_t> px = raw_png(path, w, h);
    ASSERT_EQ(h, 2);
    EXPECT_EQ(px[0], 255);  // first scanline in the file = top = red
    EXPECT_EQ(px[6], 255);
}

TEST(ImageIo, ExrRoundTripIsExactWithDepth) {
    TempDir dir;
    FrameImage f = make_frame(19, 11);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-0.5f, 4.0f);
    for (size_t i = 0; i < f.rgba.size(); ++i) {
        f.rgba[i] = glm::vec4(u(rng), u(rng), u(rng), u(rng));
        f.depth[i] = i % 3 == 0 ? std::numeric_limits<float>::infinity() : u(rng) * 1000.0f;
    }
    f.rgba[1] = glm::vec4(1e-30f, 3.4e38f, -0.0f, 0.333333333f);
    fs::path path = dir.path() / "a.exr";
    auto w = write_frame(path, f);
    ASSERT_TRUE(w) << w.error().message;
    auto r = read_frame(path);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->width, f.width);
    ASSERT_EQ(r->height, f.height);
    ASSERT_EQ(r->depth.size(), f.depth.size());
    for (size_t i = 0; i < f.rgba.size(); ++i) {
        ASSERT_EQ(r->rgba[i], f.rgba[i]) << i;
        ASSERT_EQ(r->depth[i], f.depth[i]) << i;
    }
    // The channel is called Z, so other tools find the depth.
    auto in = OIIO::ImageInput::open(path.string());
    ASSERT_TRUE(in);
    const auto& names = in->spec().channelnames;
    EXPECT_NE(std::ranges::find(names, std::string("Z")), names.end());
    EXPECT_EQ(dir.entries(), 1u);
}

TEST(ImageIo, ExrWithoutDepthHasNoZ) {
    TempDir dir;
    FrameImage f = make_frame(2, 2);
    f.depth.clear();
    f.rgba[3] = {0.1f, 0.2f, 0.3f, 0.4f};
    fs::path path = dir.path() / "nz.EXR";  // extensions are case-insensitive
    ASSERT_TRUE(write_frame(path, f));
    auto r = read_frame(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->depth.empty());
    EXPECT_EQ(r->rgba[3], f.rgba[3]);
}

TEST(ImageIo, OverwritesAnExistingFile) {
    TempDir dir;
    fs::path path = dir.path() / "o.png";
    FrameImage f = make_frame(3, 3);
    ASSERT_TRUE(write_frame(path, f));
    for (auto& p : f.rgba) p = {1, 1, 1, 1};
    ASSERT_TRUE(write_frame(path, f));
    auto r = read_frame(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->rgba[4], glm::vec4(1.0f));
    EXPECT_EQ(dir.entries(), 1u);
}

TEST(ImageIo, BadExtensionFailsCleanly) {
    TempDir dir;
    FrameImage f = make_frame(2, 2);
    for (const char* name : {"a.jpg", "a", "a.png.txt"}) {
        fs::path path = dir.path() / name;
        auto r = write_frame(path, f);
        ASSERT_FALSE(r) << name;
        EXPECT_TRUE(r.error().message.starts_with(path.string() + ": ")) << r.error().message;
        EXPECT_FALSE(fs::exists(path));
    }
    EXPECT_EQ(dir.entries(), 0u);
}

TEST(ImageIo, MissingFolderFailsCleanly) {
    TempDir dir;
    FrameImage f = make_frame(2, 2);
    for (const char* name : {"no/such/dir/a.png", "no/such/dir/a.exr"}) {
        fs::path path = dir.path() / name;
        auto r = write_frame(path, f);
        ASSERT_FALSE(r) << name;
        EXPECT_NE(r.error().message.find(path.string()), std::string::npos) << r.error().message;
    }
    EXPECT_EQ(dir.entries(), 0u);
}

TEST(ImageIo, UnwritableFolderFailsCleanly) {
    if (::geteuid() == 0) GTEST_SKIP() << "root can write anywhere";
    TempDir dir;
    fs::path ro = dir.path() / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    auto r = write_frame(ro / "a.exr", make_frame(2, 2));
    EXPECT_FALSE(r);
    fs::permissions(ro, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(ro));
}

// The temporary name adds ".tmpPID-N.png" to the name: a legal 250-byte name must still work.
TEST(ImageIo, LongestLegalNameIsWritten) {
    TempDir dir;
    for (size_t len : {size_t(200), size_t(251)}) {  // 251 + ".png" = 255 bytes, the limit
        fs::path path = dir.path() / (std::string(len, 'n') + ".png");
        auto r = write_frame(path, make_frame(2, 2));
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_TRUE(fs::is_regular_file(path));
        auto staged = stage_text(dir.path() / (std::string(len - 1, 's') + ".json"), "{}\n");
        ASSERT_TRUE(staged) << staged.error().message;
        EXPECT_LE(staged->temp_path().filename().string().size(), 255u);
        ASSERT_TRUE(staged->commit());
    }
    EXPECT_EQ(dir.entries(), 4u);  // the outputs, no temporaries
}

// Output paths checked before the work that produces them.
TEST(ImageIo, CheckOutputPathSaysWhatIsWrong) {
    TempDir dir;
    EXPECT_TRUE(check_output_path(dir.path() / "fine.json"));
    EXPECT_TRUE(check_frame_path(dir.path() / "fine.png"));
    auto expect_refused = [](const Result<void>& r, const std::string& what) {
        ASSERT_FALSE(r) << what;
        EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find("cannot write"), std::string::npos) << r.error().message;
    };
    expect_refused(check_output_path(dir.path() / "missing" / "s.json"), "does not exist");
    expect_refused(check_output_path(dir.path()), "a folder");
    expect_refused(check_output_path("/dev/null"), "a character device");
    expect_refused(check_output_path("/proc/stats.json"), "cannot create a file in the folder /proc");
    expect_refused(check_output_path(dir.path() / std::string(256, 'x')), "longer than 255 bytes");
    expect_refused(check_frame_path(dir.path() / "image.tif"), "unsupported image extension");
    EXPECT_EQ(dir.entries(), 0u);  // the probes are gone
}

TEST(ImageIo, StagedFileIsRemovedUnlessCommitted) {
    TempDir dir;
    {
        auto staged = stage_text(dir.path() / "a.json", "{}");
        ASSERT_TRUE(staged) << staged.error().message;
        EXPECT_TRUE(fs::exists(staged->temp_path()));
    }
    EXPECT_EQ(dir.entries(), 0u);
}

TEST(ImageIo, InconsistentFrameFails) {
    TempDir dir;
    FrameImage f = make_frame(2, 2);
    f.rgba.pop_back();
    EXPECT_FALSE(write_frame(dir.path() / "a.png", f));
    f = make_frame(2, 2);
    f.depth.resize(3);
    EXPECT_FALSE(write_frame(dir.path() / "a.exr", f));
    EXPECT_FALSE(write_frame(dir.path() / "a.png", FrameImage{}));
    EXPECT_EQ(dir.entries(), 0u);
}

TEST(ImageIo, ReadErrorsNameTheFile) {
    TempDir dir;
    fs::path missing = dir.path() / "missing.exr";
    auto r = read_frame(missing);
    ASSERT_FALSE(r);
    EXPECT_TRUE(r.error().message.starts_with(missing.string() + ": ")) << r.error().message;
    EXPECT_FALSE(read_frame(dir.path() / "x.bmp"));
}

}  // namespace
}  // namespace ff
