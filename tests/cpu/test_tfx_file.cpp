// TressFX reader: synthetic 3.x/4.x files for layout and error handling, and the real sample files (skipped
// with a message when the shared data folder is absent).
#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene/tfx_file.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace ff;
using ff::test::data_dir;

namespace {

void put32(std::vector<uint8_t>& o, size_t at, uint32_t v) {
    if (o.size() < at + 4) o.resize(at + 4, 0);
    for (int i = 0; i < 4; ++i) o[at + i] = uint8_t(v >> (8 * i));
}
void putf(std::vector<uint8_t>& o, size_t at, float v) { put32(o, at, std::bit_cast<uint32_t>(v)); }

// Point k of strand s, distinct per vertex so a wrong stride or offset shows.
glm::vec3 synthetic_point(uint32_t s, uint32_t k) { return {float(s), float(k) * 0.5f, float(s * 100 + k)}; }

// A 4.0 file: header, float4 positions right after it, and optionally per-strand thickness after those.
std::vector<uint8_t> make_tfx4(uint32_t strands, uint32_t per_strand, bool thickness) {
    std::vector<uint8_t> o(160, 0);
    putf(o, 0, 4.0f);
    put32(o, 4, strands);
    put32(o, 8, per_strand);
    put32(o, 12, 160);
    size_t at = 160;
    for (uint32_t s = 0; s < strands; ++s)
        for (uint32_t k = 0; k < per_strand; ++k, at += 16) {
            const glm::vec3 p = synthetic_point(s, k);
            putf(o, at, p.x);
            putf(o, at + 4, p.y);
            putf(o, at + 8, p.z);
            putf(o, at + 12, k < 2 ? 0.0f : 1.0f);  // w: fixed-vertex flag, ignored
        }
    if (thickness) {
        put32(o, 24, uint32_t(at));
        for (uint32_t s = 0; s < strands; ++s, at += 4) putf(o, at, 0.01f * float(s + 1));
    }
    return o;
}

// A 3.0 file: 296-byte header, positions offset at byte 144, float3 positions.
std::vector<uint8_t> make_tfx3(uint32_t strands, uint32_t per_strand) {
    std::vector<uint8_t> o(296, 0);
    putf(o, 0, 3.0f);
    put32(o, 4, strands);
    put32(o, 8, per_strand);
    put32(o, 144, 296);
    size_t at = 296;
    for (uint32_t s = 0; s < strands; ++s)
        for (uint32_t k = 0; k < per_strand; ++k, at += 12) {
            const glm::vec3 p = synthetic_point(s, k);
            putf(o, at, p.x);
            putf(o, at + 4, p.y);
            putf(o, at + 8, p.z);
        }
    return o;
}

void expect_error(const std::vector<uint8_t>& bytes, const std::string& field, const std::string& detail = "") {
    auto r = parse_tfx_bytes(bytes, "x.tfx");
    ASSERT_FALSE(r) << "expected an error about " << field;
    const std::string& msg = r.error().message;
    EXPECT_EQ(msg.rfind("x.tfx: " + field, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    if (!detail.empty()) {
        EXPECT_NE(msg.find(detail), std::string::npos) << msg;
    }
}

void expect_synthetic(const StrandSet& s, uint32_t strands, uint32_t per_strand) {
    ASSERT_EQ(s.strand_count(), strands);
    ASSERT_EQ(s.point_count(), size_t(strands) * per_strand);
    for (uint32_t i = 0; i <= strands; ++i) ASSERT_EQ(s.first[i], i * per_strand);
    for (uint32_t i = 0; i < strands; ++i)
        for (uint32_t k = 0; k < per_strand; ++k) ASSERT_EQ(s.points[i * per_strand + k], synthetic_point(i, k));
}

}  // namespace

TEST(TfxFile, Version4Positions) {
    auto r = parse_tfx_bytes(make_tfx4(3, 4, false), "x.tfx");
    ASSERT_TRUE(r) << r.error().message;
    expect_synthetic(*r, 3, 4);
    EXPECT_TRUE(r->thickness.empty());
    EXPECT_TRUE(r->transparency.empty());
    EXPECT_TRUE(r->color.empty());
}

TEST(TfxFile, Version4StrandThicknessBecomesPerPoint) {
    auto r = parse_tfx_bytes(make_tfx4(3, 4, true), "x.tfx");
    ASSERT_TRUE(r) << r.error().message;
    expect_synthetic(*r, 3, 4);
    ASSERT_EQ(r->thickness.size(), 12u);
    for (uint32_t i = 0; i < 12; ++i) EXPECT_FLOAT_EQ(r->thickness[i], 0.01f * float(i / 4 + 1)) << i;
}

TEST(TfxFile, Version3Positions) {
    auto r = parse_tfx_bytes(make_tfx3(5, 4), "x.tfx");
    ASSERT_TRUE(r) << r.error().message;
    expect_synthetic(*r, 5, 4);
    EXPECT_TRUE(r->thickness.empty());
}

TEST(TfxFile, ShortFiles) {
    expect_error(std::vector<uint8_t>(8, 0), "header", "8 bytes");
    std::vector<uint8_t> v4 = make_tfx4(1, 4, false);
    v4.resize(100);
    expect_error(v4, "header", "shorter than the 160-byte");
    std::vector<uint8_t> v3 = make_tfx3(1, 4);
    v3.resize(200);
    expect_error(v3, "header", "shorter than the 296-byte");
}

TEST(TfxFile, UnsupportedVersion) {
    std::vector<uint8_t> o = make_tfx4(1, 4, false);
    putf(o, 0, 2.0f);
    expect_error(o, "version", "not a supported");
    putf(o, 0, std::numeric_limits<float>::quiet_NaN());
    expect_error(o, "version");
}

TEST(TfxFile, BadCounts) {
    std::vector<uint8_t> o = make_tfx4(2, 4, false);
    put32(o, 4, 0);
    expect_error(o, "numHairStrands", "no strands");
    o = make_tfx4(2, 4, false);
    put32(o, 8, 1);
    expect_error(o, "numVerticesPerStrand", "at least 2");
    // 2^32-1 squared: must be rejected from the header alone, without allocating.
    o = make_tfx4(2, 4, false);
    put32(o, 4, 0xffffffffu);
    put32(o, 8, 0xffffffffu);
    expect_error(o, "numHairStrands", "exceed");
    // Large but representable: positions would run past the end of the file.
    o = make_tfx4(2, 4, false);
    put32(o, 4, 0x10000000u);
    put32(o, 8, 8);
    expect_error(o, "offsetVertexPosition", "runs past the end");
}

TEST(TfxFile, BadOffsets) {
    std::vector<uint8_t> o = make_tfx4(2, 4, false);
    put32(o, 12, 0);
    expect_error(o, "offsetVertexPosition", "no positions");
    put32(o, 12, 40);
    expect_error(o, "offsetVertexPosition", "into the 160-byte header");
    put32(o, 12, 0xfffffff0u);
    expect_error(o, "offsetVertexPosition", "runs past the end");
    o = make_tfx4(2, 4, false);
    put32(o, 24, uint32_t(o.size() - 4));  // thickness for 2 strands needs 8 bytes
    expect_error(o, "offsetStrandThickness", "runs past the end");
    o = make_tfx4(2, 4, false);
    put32(o, 16, uint32_t(o.size()));  // strand UVs need 16 bytes
    expect_error(o, "offsetStrandUV", "runs past the end");
    std::vector<uint8_t> v3 = make_tfx3(2, 4);
    put32(v3, 144, 300);  // 4 bytes later: the last point runs past the end
    expect_error(v3, "offsetVertexPosition", "runs past the end");
}

// The arrays must account for the whole file, aligned and without overlaps, as every exporter writes them:
// a header that declares too few strands or vertices would otherwise leave the rest silently unread.
TEST(TfxFile, ArraysAccountForTheWholeFile) {
    std::vector<uint8_t> o = make_tfx4(3, 4, false);
    put32(o, 4, 2);  // 2 of the 3 strands declared: one strand's positions left over
    expect_error(o, "file", "64 bytes unaccounted for (numHairStrands 2");
    o = make_tfx4(2, 4, false);
    put32(o, 8, 3);  // 3 of 4 vertices per strand declared
    expect_error(o, "file", "32 bytes unaccounted for");
    o = make_tfx4(2, 4, true);
    o.resize(o.size() + 4, 0);  // trailing padding
    expect_error(o, "file", "4 bytes unaccounted for");
    std::vector<uint8_t> v3 = make_tfx3(3, 4);
    put32(v3, 4, 2);
    expect_error(v3, "file", "48 bytes unaccounted for");
    // Misaligned and overlapping arrays.
    o = make_tfx4(2, 4, true);
    put32(o, 24, uint32_t(o.size() - 8 - 2));
    expect_error(o, "offsetStrandThickness", "not a multiple of 4");
    o = make_tfx4(2, 4, true);
    put32(o, 24, uint32_t(o.size() - 8 - 16));  // thickness starts inside the last position
    expect_error(o, "offsetStrandThickness", "overlaps offsetVertexPosition's");
    // An undocumented vertex-colour array runs to the end of the file, and must come last.
    o = make_tfx4(2, 4, false);
    const uint32_t colors_at = uint32_t(o.size());
    o.resize(o.size() + 8 * 16, 0);
    put32(o, 28, colors_at);
    auto r = parse_tfx_bytes(o, "x.tfx");
    ASSERT_TRUE(r) << r.error().message;
    expect_synthetic(*r, 2, 4);
    put32(o, 16, uint32_t(o.size() - 16));  // strand UVs inside the colours
    expect_error(o, "offsetStrandUV", "overlaps offsetVertexColor's");
}

TEST(TfxFile, NonFiniteValues) {
    std::vector<uint8_t> o = make_tfx4(2, 4, true);
    putf(o, 160 + 16 * 6 + 4, std::numeric_limits<float>::infinity());
    expect_error(o, "positions[6].y", "not a finite number");
    o = make_tfx4(2, 4, true);
    putf(o, 160 + 16 * 8 + 4, -1.0f);
    expect_error(o, "thickness[1]");
    std::vector<uint8_t> v3 = make_tfx3(2, 4);
    putf(v3, 296 + 12 * 5 + 8, std::numeric_limits<float>::quiet_NaN());
    expect_error(v3, "positions[5].z", "not a finite number");
}

TEST(TfxFile, EveryTruncationFailsCleanly) {
    for (const auto& good : {make_tfx4(2, 4, true), make_tfx3(2, 4)}) {
        ASSERT_TRUE(parse_tfx_bytes(good, "x.tfx"));
        for (size_t len = 0; len < good.size(); ++len) {
            std::vector<uint8_t> cut(good.begin(), good.begin() + std::ptrdiff_t(len));
            auto r = parse_tfx_bytes(cut, "x.tfx");
            ASSERT_FALSE(r) << "length " << len << " was accepted";
            EXPECT_EQ(r.error().message.rfind("x.tfx: ", 0), 0u) << r.error().message;
        }
    }
}

TEST(TfxFile, ReadMissingFileNamesIt) {
    auto r = read_tfx_file("/nonexistent/dir/missing.tfx");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("missing.tfx"), std::string::npos) << r.error().message;
}

struct RealTfx {
    const char* file;
    uint32_t strands;
    uint32_t per_strand;
    float min_diagonal;  // bounding-box diagonal range in the file's own units
    float max_diagonal;
};

class RealTfxFiles : public ::testing::TestWithParam<RealTfx> {};

TEST_P(RealTfxFiles, CountsAndGeometry) {
    const RealTfx& want = GetParam();
    const fs::path path = data_dir() / want.file;
    FF_REQUIRE_FILE(path);
    auto r = read_tfx_file(path);
    ASSERT_TRUE(r) << r.error().message;
    const StrandSet& s = *r;
    ASSERT_EQ(s.strand_count(), want.strands);
    ASSERT_EQ(s.point_count(), size_t(want.strands) * want.per_strand);
    for (size_t i = 0; i <= s.strand_count(); ++i) ASSERT_EQ(s.first[i], i * want.per_strand);
    Bounds b;
    for (const auto& p : s.points) {
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
        b.grow(p);
    }
    const float diagonal = glm::length(b.extent());
    EXPECT_GT(diagonal, want.min_diagonal);
    EXPECT_LT(diagonal, want.max_diagonal);
    // Strands are continuous curves: every segment is short relative to the whole model. A wrong stride or
    // offset interleaves unrelated coordinates and breaks this.
    float longest = 0.0f;
    for (size_t i = 0; i < s.strand_count(); ++i)
        for (uint32_t k = s.first[i] + 1; k < s.first[i + 1]; ++k)
            longest = std::max(longest, glm::length(s.points[k] - s.points[k - 1]));
    EXPECT_LT(longest, 0.5f * diagonal);
    EXPECT_TRUE(s.thickness.empty());  // none of the samples has a thickness array
}

INSTANTIATE_TEST_SUITE_P(Samples, RealTfxFiles,
                         ::testing::Values(RealTfx{"Ratboy_mohawk.tfx", 2228, 32, 0.5f, 3.0f},
                                           RealTfx{"bear_v3.tfx", 48113, 4, 50.0f, 500.0f},
                                           RealTfx{"sintel_lite_hair.tfx", 228, 32, 10.0f, 100.0f},
                                           RealTfx{"SintelHairOriginal-sintel_hair.16points.tfx", 11400, 16, 0.1f,
                                                   2.0f}),
                         [](const auto& info) {
                             std::string n = info.param.file;
                             n = n.substr(0, n.find('.'));
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });
