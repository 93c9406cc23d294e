// .hair reader/writer: round trips for every attribute combination, and each malformed-input case reports the
// file and the field instead of crashing or reading out of bounds.
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene/generators.h"
#include "scene/hair_file.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace ff;
using ff::test::TempDir;

namespace {

// An independent encoder for raw files, so reader tests do not depend on the writer under test. Every field is
// settable, including inconsistent ones.
struct RawHair {
    char magic[4] = {'H', 'A', 'I', 'R'};
    uint32_t hair_count = 0;
    uint32_t point_count = 0;
    uint32_t flags = 0;
    uint32_t default_segments = 0;
    float default_thickness = 0.5f;
    float default_transparency = 0.25f;
    float default_color[3] = {0.1f, 0.2f, 0.3f};
    std::string info;
    std::vector<uint16_t> segments;
    std::vector<float> points;  // 3 per point
    std::vector<float> thickness;
    std::vector<float> transparency;
    std::vector<float> color;  // 3 per point

    void put32(std::vector<uint8_t>& o, uint32_t v) const {
        for (int i = 0; i < 4; ++i) o.push_back(uint8_t(v >> (8 * i)));
    }
    void putf(std::vector<uint8_t>& o, float v) const { put32(o, std::bit_cast<uint32_t>(v)); }

    std::vector<uint8_t> bytes() const {
        std::vector<uint8_t> o(magic, magic + 4);
        put32(o, hair_count);
        put32(o, point_count);
        put32(o, flags);
        put32(o, default_segments);
        putf(o, default_thickness);
        putf(o, default_transparency);
        for (float c : default_color) putf(o, c);
        std::vector<uint8_t> inf(88, 0);
        std::memcpy(inf.data(), info.data(), std::min<size_t>(info.size(), 88));
        o.insert(o.end(), inf.begin(), inf.end());
        EXPECT_EQ(o.size(), 128u);
        for (uint16_t s : segments) {
            o.push_back(uint8_t(s));
            o.push_back(uint8_t(s >> 8));
        }
        for (float v : points) putf(o, v);
        for (float v : thickness) putf(o, v);
        for (float v : transparency) putf(o, v);
        for (float v : color) putf(o, v);
        return o;
    }
};

// A valid file: 3 hairs with 2, 0 and 4 segments (9 points), all arrays present.
RawHair valid_raw() {
    RawHair r;
    r.hair_count = 3;
    r.point_count = 9;
    r.flags = 0x1f;
    r.segments = {2, 0, 4};
    for (int i = 0; i < 9; ++i) {
        r.points.insert(r.points.end(), {float(i), float(i) * 0.5f, -float(i)});
        r.thickness.push_back(0.01f * float(i));
        r.transparency.push_back(0.1f * float(i % 5));
        r.color.insert(r.color.end(), {0.1f * float(i), 0.5f, 1.0f});
    }
    r.info = "unit test";
    return r;
}

// A sample to write: strands of varied length including a single-point (0-segment) strand.
HairFile sample(bool thickness, bool transparency, bool color) {
    HairFile h;
    StrandSet& s = h.strands;
    const uint32_t lengths[] = {1, 5, 17, 2, 1, 64};
    uint32_t k = 0;
    for (uint32_t n : lengths) {
        for (uint32_t i = 0; i < n; ++i, ++k) {
            s.points.push_back({std::sin(float(k)), 0.37f * float(k), -1.0f / float(k + 1)});
            s.thickness.push_back(0.001f * float(k + 1));
            s.transparency.push_back(float(k % 11) / 10.0f);
            s.color.push_back({float(k % 3) / 2.0f, 0.25f, float(k % 7) / 6.0f});
        }
        s.first.push_back(k);
    }
    h.has_thickness = thickness;
    h.has_transparency = transparency;
    h.has_color = color;
    if (!thickness) s.thickness.clear();
    if (!transparency) s.transparency.clear();
    if (!color) s.color.clear();
    h.default_thickness = 0.02f;
    h.default_transparency = 0.3f;
    h.default_color = {0.9f, 0.6f, 0.3f};
    h.info = "filiform round trip";
    return h;
}

std::string error_of(const std::vector<uint8_t>& bytes, const std::string& name = "x.hair") {
    auto r = parse_hair_bytes(bytes, name);
    if (r) return "";
    return r.error().message;
}

// The message names the file and the field, and is a single line.
void expect_error(const std::vector<uint8_t>& bytes, const std::string& field, const std::string& detail = "") {
    const std::string msg = error_of(bytes);
    ASSERT_FALSE(msg.empty()) << "expected an error about " << field;
    EXPECT_EQ(msg.rfind("x.hair: " + field, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    if (!detail.empty()) {
        EXPECT_NE(msg.find(detail), std::string::npos) << msg;
    }
}

}  // namespace

TEST(HairFile, ParsesValidFileWithAllArrays) {
    auto r = parse_hair_bytes(valid_raw().bytes(), "x.hair");
    ASSERT_TRUE(r) << r.error().message;
    const StrandSet& s = r->strands;
    EXPECT_EQ(s.first, (std::vector<uint32_t>{0, 3, 4, 9}));
    ASSERT_EQ(s.point_count(), 9u);
    EXPECT_EQ(s.points[4], glm::vec3(4.0f, 2.0f, -4.0f));
    EXPECT_FLOAT_EQ(s.thickness[7], 0.07f);
    EXPECT_FLOAT_EQ(s.transparency[6], 0.1f);
    EXPECT_EQ(s.color[8], glm::vec3(0.8f, 0.5f, 1.0f));
    EXPECT_TRUE(r->has_thickness && r->has_transparency && r->has_color);
    EXPECT_EQ(r->info, "unit test");
}

TEST(HairFile, MissingArraysUseHeaderDefaultsAndDefaultSegments) {
    RawHair r;
    r.hair_count = 3;
    r.default_segments = 2;
    r.point_count = 9;
    r.flags = 0x2;  // points only
    for (int i = 0; i < 27; ++i) r.points.push_back(float(i));
    r.info = std::string(88, 'i');  // no NUL terminator: the reader must stop at 88 bytes
    auto h = parse_hair_bytes(r.bytes(), "x.hair");
    ASSERT_TRUE(h) << h.error().message;
    EXPECT_EQ(h->strands.first, (std::vector<uint32_t>{0, 3, 6, 9}));
    EXPECT_FALSE(h->has_thickness || h->has_transparency || h->has_color);
    EXPECT_EQ(h->strands.thickness, std::vector<float>(9, 0.5f));
    EXPECT_EQ(h->strands.transparency, std::vector<float>(9, 0.25f));
    EXPECT_EQ(h->strands.color, std::vector<glm::vec3>(9, glm::vec3(0.1f, 0.2f, 0.3f)));
    EXPECT_EQ(h->info, std::string(88, 'i'));
    EXPECT_EQ(h->strands.points[8], glm::vec3(24.0f, 25.0f, 26.0f));
}

TEST(HairFile, EmptyFileWithNoHairsIsValid) {
    RawHair r;
    r.flags = 0x3;
    auto h = parse_hair_bytes(r.bytes(), "x.hair");
    ASSERT_TRUE(h) << h.error().message;
    EXPECT_EQ(h->strands.strand_count(), 0u);
    EXPECT_EQ(h->strands.point_count(), 0u);
}

TEST(HairFile, RoundTripEveryFlagCombination) {
    TempDir dir;
    for (int mask = 0; mask < 8; ++mask) {
        SCOPED_TRACE("mask " + std::to_string(mask));
        const HairFile in = sample(mask & 1, mask & 2, mask & 4);
        const fs::path path = dir.path() / ("rt" + std::to_string(mask) + ".hair");
        auto w = write_hair_file(path, in);
        ASSERT_TRUE(w) << w.error().message;
        EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
        // Size: header + segments + points + the present arrays, nothing more.
        const size_t n = in.strands.point_count();
        const size_t expect = 128 + 2 * in.strands.strand_count() + 12 * n + (mask & 1 ? 4 * n : 0) +
                              (mask & 2 ? 4 * n : 0) + (mask & 4 ? 12 * n : 0);
        EXPECT_EQ(fs::file_size(path), expect);

        auto out = read_hair_file(path);
        ASSERT_TRUE(out) << out.error().message;
        EXPECT_EQ(out->strands.first, in.strands.first);
        EXPECT_EQ(out->strands.points, in.strands.points);
        EXPECT_EQ(out->has_thickness, in.has_thickness);
        EXPECT_EQ(out->has_transparency, in.has_transparency);
        EXPECT_EQ(out->has_color, in.has_color);
        EXPECT_EQ(out->strands.thickness, in.has_thickness ? in.strands.thickness : std::vector<float>(n, 0.02f));
        EXPECT_EQ(out->strands.transparency,
                  in.has_transparency ? in.strands.transparency : std::vector<float>(n, 0.3f));
        EXPECT_EQ(out->strands.color,
                  in.has_color ? in.strands.color : std::vector<glm::vec3>(n, glm::vec3(0.9f, 0.6f, 0.3f)));
        EXPECT_EQ(out->default_thickness, in.default_thickness);
        EXPECT_EQ(out->default_transparency, in.default_transparency);
        EXPECT_EQ(out->default_color, in.default_color);
        EXPECT_EQ(out->info, in.info);
    }
}

TEST(HairFile, RoundTripInMemoryBytesAreStable) {
    // encode(decode(encode(x))) == encode(x): the writer loses nothing the reader reads.
    const HairFile in = sample(true, false, true);
    auto a = encode_hair_bytes(in, "a.hair");
    ASSERT_TRUE(a) << a.error().message;
    auto h = parse_hair_bytes(*a, "a.hair");
    ASSERT_TRUE(h) << h.error().message;
    auto b = encode_hair_bytes(*h, "a.hair");
    ASSERT_TRUE(b);
    EXPECT_EQ(*a, *b);
}

TEST(HairFile, ShortHeader) {
    std::vector<uint8_t> bytes = valid_raw().bytes();
    bytes.resize(60);
    expect_error(bytes, "header", "file is 60 bytes, shorter than the 128-byte header");
}

TEST(HairFile, BadMagic) {
    RawHair r = valid_raw();
    r.magic[0] = 'B';
    expect_error(r.bytes(), "header", "magic");
}

TEST(HairFile, PointsArrayRequired) {
    RawHair r = valid_raw();
    r.flags = 0x1d;  // everything but points
    r.points.clear();
    expect_error(r.bytes(), "flags", "points");
}

TEST(HairFile, SegmentSumMismatch) {
    RawHair r;
    r.hair_count = 10;
    r.point_count = 1000;
    r.flags = 0x3;
    r.segments.assign(10, 98);  // 10 * 99 = 990 points
    r.points.assign(3 * 1000, 0.0f);
    expect_error(r.bytes(), "point_count", "header says 1000 points but the segments array sums to 990");
}

TEST(HairFile, DefaultSegmentsMismatch) {
    RawHair r;
    r.hair_count = 4;
    r.default_segments = 3;  // 16 points needed
    r.point_count = 15;
    r.flags = 0x2;
    r.points.assign(3 * 15, 0.0f);
    expect_error(r.bytes(), "point_count", "16");
}

TEST(HairFile, NonFinitePoint) {
    RawHair r;
    r.hair_count = 1;
    r.point_count = 20;
    r.flags = 0x3;
    r.segments = {19};
    r.points.assign(60, 1.0f);
    r.points[17 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
    expect_error(r.bytes(), "points[17].y", "not a finite number");
    r.points[17 * 3 + 1] = 0.0f;
    r.points[3 * 3 + 2] = std::numeric_limits<float>::infinity();
    expect_error(r.bytes(), "points[3].z", "not a finite number");
}

TEST(HairFile, SizeMismatchTruncatedAndTrailing) {
    const std::vector<uint8_t> good = valid_raw().bytes();
    const size_t need = good.size();
    std::vector<uint8_t> shorter(good.begin(), good.end() - 1);
    expect_error(shorter, "size: file size " + std::to_string(need - 1),
                 "does not match the " + std::to_string(need) + " bytes the header's arrays need");
    std::vector<uint8_t> longer = good;
    longer.push_back(0);
    expect_error(longer, "size: file size " + std::to_string(need + 1),
                 "does not match the " + std::to_string(need) + " bytes the header's arrays need");
}

TEST(HairFile, HugeCountsAreRejectedBeforeAllocating) {
    // 2^32-1 hairs of 2^32 points each: the product overflows 32 bits (not 64) and must not wrap to a match.
    RawHair r;
    r.hair_count = 0xffffffffu;
    r.default_segments = 0xffffffffu;
    r.point_count = 0xffffffffu;
    r.flags = 0x2;
    expect_error(r.bytes(), "point_count", "need 18446744069414584320");
    // 2^31 hairs of 2 points: 2^32 points wraps to 0 in 32-bit math.
    r.hair_count = 0x80000000u;
    r.default_segments = 1;
    r.point_count = 0;
    expect_error(r.bytes(), "point_count", "need 4294967296");
    // Counts that fit 64 bits but not the file: caught by the size check, no 50 GB allocation attempted.
    RawHair s;
    s.hair_count = 0xffffffffu;
    s.point_count = 0xffffffffu;
    s.flags = 0x1f;
    expect_error(s.bytes(), "size: file size 128", "does not match");
    // A lying point_count with a consistent-looking default segment count.
    RawHair t;
    t.hair_count = 0x7fffffffu;
    t.default_segments = 1;
    t.point_count = 0xfffffffeu;
    t.flags = 0x2;
    expect_error(t.bytes(), "size: file size 128", "does not match");
}

TEST(HairFile, BadThickness) {
    RawHair r = valid_raw();
    r.thickness[2] = -0.5f;
    expect_error(r.bytes(), "thickness[2]", "negative");
    r.thickness[2] = std::numeric_limits<float>::quiet_NaN();
    expect_error(r.bytes(), "thickness[2]", "not a finite number");
    // The header default matters only when the array is absent.
    RawHair d = valid_raw();
    d.default_thickness = -1.0f;
    EXPECT_EQ(error_of(d.bytes()), "");
    d.flags &= ~0x4u;
    d.thickness.clear();
    expect_error(d.bytes(), "default_thickness", "negative");
}

TEST(HairFile, BadTransparency) {
    RawHair r = valid_raw();
    r.transparency[1] = 1.5f;
    expect_error(r.bytes(), "transparency[1]", "outside [0, 1]");
    r.transparency[1] = -0.01f;
    expect_error(r.bytes(), "transparency[1]", "outside [0, 1]");
    r.transparency[1] = std::numeric_limits<float>::quiet_NaN();
    expect_error(r.bytes(), "transparency[1]", "not a finite number");
    RawHair d = valid_raw();
    d.flags &= ~0x8u;
    d.transparency.clear();
    d.default_transparency = 2.0f;
    expect_error(d.bytes(), "default_transparency", "outside [0, 1]");
}

TEST(HairFile, BadColor) {
    RawHair r = valid_raw();
    r.color[3 * 4 + 1] = std::numeric_limits<float>::infinity();
    expect_error(r.bytes(), "color[4].g", "not a finite number");
}

TEST(HairFile, ZeroSegmentHairIsKept) {
    RawHair r;
    r.hair_count = 2;
    r.point_count = 3;
    r.flags = 0x3;
    r.segments = {0, 1};
    r.points.assign(9, 0.5f);
    auto h = parse_hair_bytes(r.bytes(), "x.hair");
    ASSERT_TRUE(h) << h.error().message;
    EXPECT_EQ(h->strands.first, (std::vector<uint32_t>{0, 1, 3}));
}

TEST(HairFile, EveryTruncationFailsCleanly) {
    const std::vector<uint8_t> good = valid_raw().bytes();
    ASSERT_TRUE(parse_hair_bytes(good, "x.hair"));
    for (size_t len = 0; len < good.size(); ++len) {
        // A fresh allocation of exactly len bytes, so ASan flags any read past the end.
        std::vector<uint8_t> cut(good.begin(), good.begin() + std::ptrdiff_t(len));
        auto r = parse_hair_bytes(cut, "x.hair");
        ASSERT_FALSE(r) << "length " << len << " was accepted";
        EXPECT_EQ(r.error().message.rfind("x.hair: ", 0), 0u) << r.error().message;
    }
}

TEST(HairFile, CorruptedBytesNeverCrash) {
    // Deterministic single-byte corruptions everywhere: the result may be valid or an error, never a crash.
    const std::vector<uint8_t> good = valid_raw().bytes();
    size_t errors = 0;
    for (size_t i = 0; i < good.size(); ++i) {
        for (uint8_t v : {uint8_t(0x00), uint8_t(0xff), uint8_t(0x7f), uint8_t(good[i] ^ 0x80)}) {
            std::vector<uint8_t> bad = good;
            bad[i] = v;
            auto r = parse_hair_bytes(bad, "x.hair");
            if (!r) {
                ++errors;
                EXPECT_EQ(r.error().message.rfind("x.hair: ", 0), 0u);
            } else {
                EXPECT_TRUE(ff::validate(r->strands, "x.hair"));
            }
        }
    }
    EXPECT_GT(errors, 0u);
}

TEST(HairFile, ReadMissingFileNamesIt) {
    auto r = read_hair_file("/nonexistent/dir/missing.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("missing.hair"), std::string::npos) << r.error().message;
}

TEST(HairFile, ReadNamesTheFileInErrors) {
    TempDir dir;
    const fs::path path = dir.path() / "short.hair";
    {
        std::ofstream o(path, std::ios::binary);
        o << "HAIR";
    }
    auto r = read_hair_file(path);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("short.hair: header: file is 4 bytes"), std::string::npos)
        << r.error().message;
}

TEST(HairFile, WriterRejectsUnrepresentableInputAndLeavesExistingFile) {
    TempDir dir;
    const fs::path path = dir.path() / "keep.hair";
    ASSERT_TRUE(write_hair_file(path, sample(true, true, true)));
    const auto before = fs::file_size(path);

    HairFile bad = sample(true, false, false);
    bad.strands.thickness.pop_back();  // has_thickness with a short array
    auto r = write_hair_file(path, bad);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("keep.hair: thickness"), std::string::npos) << r.error().message;

    HairFile too_long;
    too_long.strands.points.assign(65537, glm::vec3(0.0f));
    too_long.strands.first = {0, 65537};
    r = write_hair_file(path, too_long);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("strands[0]"), std::string::npos) << r.error().message;

    HairFile empty_strand = sample(false, false, false);
    empty_strand.strands.first.insert(empty_strand.strands.first.begin() + 1, 0u);  // strand 0 has no points
    r = write_hair_file(path, empty_strand);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("strands[0]"), std::string::npos) << r.error().message;

    HairFile long_info = sample(false, false, false);
    long_info.info = std::string(89, 'x');
    r = write_hair_file(path, long_info);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("info"), std::string::npos) << r.error().message;

    HairFile bad_default = sample(false, false, false);
    bad_default.default_transparency = 3.0f;
    EXPECT_FALSE(write_hair_file(path, bad_default));

    EXPECT_EQ(fs::file_size(path), before);
    EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
    EXPECT_TRUE(read_hair_file(path));
}

TEST(HairFile, WriteIntoMissingFolderFailsWithoutFile) {
    TempDir dir;
    const fs::path path = dir.path() / "no_such_dir" / "out.hair";
    auto r = write_hair_file(path, sample(false, false, false));
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("out.hair"), std::string::npos) << r.error().message;
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}
