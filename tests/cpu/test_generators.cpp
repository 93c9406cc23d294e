// Built-in strand generators and StrandSet helpers: determinism, counts, root placement and distribution,
// lengths, and the scalp never entering its sphere.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene/generators.h"

using namespace ff;

namespace {

float arc_length(const StrandSet& s, size_t i) {
    float len = 0.0f;
    for (uint32_t k = s.first[i] + 1; k < s.first[i + 1]; ++k) len += glm::length(s.points[k] - s.points[k - 1]);
    return len;
}

// Distance from p to triangle abc's plane and whether p projects inside it (barycentric, with tolerance).
bool on_triangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float eps) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    if (std::abs(glm::dot(p - a, n)) > eps) return false;
    const glm::vec3 v0 = b - a, v1 = c - a, v2 = p - a;
    const float d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
    const float d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1);
    const float den = d00 * d11 - d01 * d01;
    const float v = (d11 * d20 - d01 * d21) / den;
    const float w = (d00 * d21 - d01 * d20) / den;
    return v >= -eps && w >= -eps && v + w <= 1.0f + eps;
}

// Two disjoint triangles in the y = 0 plane facing +Y, with areas 1 and 3.
Mesh two_triangles() {
    Mesh m;
    m.name = "two";
    m.positions = {{0, 0, 0}, {0, 0, -1}, {2, 0, 0},     // area 1 (legs 1 and 2)
                   {5, 0, 0}, {5, 0, -2}, {8, 0, 0}};    // area 3 (legs 2 and 3)
    m.normals.assign(6, glm::vec3(0, 1, 0));
    m.indices = {0, 2, 1, 3, 5, 4};  // counter-clockwise seen from +Y: normal +Y
    return m;
}

ScalpParams small_scalp() {
    ScalpParams p;
    p.count = 2000;
    p.segments = 12;
    p.length = 0.5f;
    p.fall = 0.6f;
    p.sphere_center = {0.2f, 1.5f, -0.1f};
    p.sphere_radius = 0.3f;
    return p;
}

}  // namespace

TEST(Pcg32, KnownSequenceAndRange) {
    // Fixed outputs pin the generator bit for bit (any change alters every scene's hair).
    Pcg32 a(42), b(42), c(43);
    std::vector<uint32_t> va, vb, vc;
    for (int i = 0; i < 16; ++i) {
        va.push_back(a.next_u32());
        vb.push_back(b.next_u32());
        vc.push_back(c.next_u32());
    }
    EXPECT_EQ(va, vb);
    EXPECT_NE(va, vc);
    Pcg32 r(7);
    double sum = 0.0;
    for (int i = 0; i < 100000; ++i) {
        const float f = r.next_float();
        ASSERT_GE(f, 0.0f);
        ASSERT_LT(f, 1.0f);
        sum += f;
    }
    EXPECT_NEAR(sum / 100000.0, 0.5, 0.01);
}

TEST(Pcg32, MatchesReferenceImplementation) {
    // Reference values of pcg32 (XSH-RR, 64-bit state) seeded with the reference procedure: initstate 42,
    // initseq 54, as in the PCG authors' demo program.
    Pcg32 r(42, 54);
    const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    for (uint32_t e : expected) EXPECT_EQ(r.next_u32(), e);
}

TEST(Scalp, DeterministicPerSeed) {
    const ScalpParams p = small_scalp();
    const StrandSet a = generate_scalp(p, 7, nullptr).value();
    const StrandSet b = generate_scalp(p, 7, nullptr).value();
    const StrandSet c = generate_scalp(p, 8, nullptr).value();
    EXPECT_EQ(a.first, b.first);
    EXPECT_EQ(a.points, b.points);
    ASSERT_EQ(a.points.size(), c.points.size());
    EXPECT_NE(a.points, c.points);
    EXPECT_NE(a.points[0], c.points[0]);
}

TEST(Scalp, CountsAndEmptyAttributes) {
    ScalpParams p = small_scalp();
    p.count = 123;
    p.segments = 7;
    const StrandSet s = generate_scalp(p, 1, nullptr).value();
    ASSERT_EQ(s.strand_count(), 123u);
    ASSERT_EQ(s.point_count(), 123u * 8u);
    for (size_t i = 0; i < s.strand_count(); ++i) ASSERT_EQ(s.first[i + 1] - s.first[i], 8u);
    EXPECT_TRUE(s.thickness.empty());
    EXPECT_TRUE(s.transparency.empty());
    EXPECT_TRUE(s.color.empty());
    EXPECT_TRUE(validate(s, "scalp"));
}

TEST(Scalp, RootsOnSphereWithinCoverage) {
    ScalpParams p = small_scalp();
    p.coverage_deg = 70.0f;
    const StrandSet s = generate_scalp(p, 3, nullptr).value();
    const float cos_max = std::cos(70.0f * 3.14159265f / 180.0f);
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 d = s.points[s.first[i]] - p.sphere_center;
        ASSERT_NEAR(glm::length(d), p.sphere_radius, 1e-5f) << i;
        ASSERT_GE(d.y / glm::length(d), cos_max - 1e-5f) << i;
    }
}

TEST(Scalp, RootsUniformByArea) {
    // On a 90-degree cap, the band within 60 degrees of +Y holds exactly half the area (area ~ 1 - cos theta).
    // Sampling theta uniformly instead would put two thirds there.
    ScalpParams p = small_scalp();
    p.count = 20000;
    p.segments = 1;
    p.coverage_deg = 90.0f;
    const StrandSet s = generate_scalp(p, 11, nullptr).value();
    size_t inner = 0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 d = glm::normalize(s.points[s.first[i]] - p.sphere_center);
        if (d.y > 0.5f) ++inner;
    }
    EXPECT_NEAR(double(inner) / double(p.count), 0.5, 0.015);  // ~4 sigma
    // Azimuth too: the +X half holds half of the roots.
    size_t east = 0;
    for (size_t i = 0; i < s.strand_count(); ++i)
        if (s.points[s.first[i]].x > p.sphere_center.x) ++east;
    EXPECT_NEAR(double(east) / double(p.count), 0.5, 0.015);
}

TEST(Scalp, ArcLengthWithinJitter) {
    for (float fall : {0.0f, 0.6f, 1.0f}) {
        SCOPED_TRACE("fall " + std::to_string(fall));
        ScalpParams p = small_scalp();
        p.fall = fall;
        const StrandSet s = generate_scalp(p, 5, nullptr).value();
        float lo = 1e9f, hi = 0.0f;
        for (size_t i = 0; i < s.strand_count(); ++i) {
            const float len = arc_length(s, i);
            lo = std::min(lo, len);
            hi = std::max(hi, len);
        }
        // +-15% jitter; 1% slack for the push out of the sphere.
        EXPECT_GE(lo, 0.85f * p.length * 0.99f);
        EXPECT_LE(hi, 1.15f * p.length * 1.01f);
        // The jitter is really used.
        EXPECT_LT(lo, 0.9f * p.length);
        EXPECT_GT(hi, 1.1f * p.length);
    }
}

TEST(Scalp, NoPointInsideTheSphere) {
    size_t near_surface = 0;
    for (float length : {0.3f, 1.0f}) {
        for (float fall : {0.0f, 0.5f, 1.0f}) {
            ScalpParams p = small_scalp();
            p.fall = fall;
            p.coverage_deg = 130.0f;
            p.curl = 0.03f;
            p.curl_period = 0.05f;
            p.wave = 0.02f;
            p.length = length;
            const StrandSet s = generate_scalp(p, 9, nullptr).value();
            for (size_t i = 0; i < s.strand_count(); ++i) {
                for (uint32_t k = s.first[i] + 1; k < s.first[i + 1]; ++k) {
                    const float r = glm::length(s.points[k] - p.sphere_center);
                    ASSERT_GE(r, p.sphere_radius * 1.02f * (1.0f - 1e-5f))
                        << "length " << length << " fall " << fall << " strand " << i;
                    if (r < p.sphere_radius * 1.03f) ++near_surface;
                }
            }
        }
    }
    // Short hanging hair from the lower cap runs along the surface, so the constraint is actually exercised.
    EXPECT_GT(near_surface, 50u);
}

TEST(Scalp, FallZeroIsStraightAlongNormal) {
    ScalpParams p = small_scalp();
    p.fall = 0.0f;
    const StrandSet s = generate_scalp(p, 2, nullptr).value();
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 root = s.points[s.first[i]];
        const glm::vec3 n = glm::normalize(root - p.sphere_center);
        const glm::vec3 tip = s.points[s.first[i + 1] - 1];
        const glm::vec3 d = tip - root;
        ASSERT_GT(glm::dot(glm::normalize(d), n), 0.9999f) << i;
    }
}

TEST(Scalp, FallBendsTowardMinusY) {
    auto mean_tip_dy = [](float fall) {
        ScalpParams p = small_scalp();
        p.fall = fall;
        const StrandSet s = generate_scalp(p, 4, nullptr).value();
        double sum = 0.0;
        for (size_t i = 0; i < s.strand_count(); ++i) sum += s.points[s.first[i + 1] - 1].y - s.points[s.first[i]].y;
        return sum / double(s.strand_count());
    };
    const double straight = mean_tip_dy(0.0f), half = mean_tip_dy(0.5f), hanging = mean_tip_dy(1.0f);
    EXPECT_GT(straight, half);
    EXPECT_GT(half, hanging);
    EXPECT_LT(hanging, -0.2);  // hanging hair ends well below its root
}

TEST(Scalp, CurlOffsetsAroundTheAxis) {
    ScalpParams p = small_scalp();
    p.fall = 0.0f;
    p.curl = 0.02f;
    p.curl_period = 0.05f;
    p.segments = 64;
    const StrandSet s = generate_scalp(p, 6, nullptr).value();
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 root = s.points[s.first[i]];
        const glm::vec3 axis = glm::normalize(root - p.sphere_center);
        for (uint32_t k = s.first[i] + 32; k < s.first[i + 1]; ++k) {  // the second half: past the fade-in ramp
            const glm::vec3 d = s.points[k] - root;
            sum += glm::length(d - glm::dot(d, axis) * axis);
            ++n;
        }
    }
    EXPECT_NEAR(sum / double(n), p.curl, 0.1 * p.curl);
}

TEST(Scalp, OnMeshUsesUpwardTrianglesOnly) {
    Mesh m = two_triangles();
    // Flip the big triangle to face -Y: it must get no roots.
    std::swap(m.indices[4], m.indices[5]);
    for (int i = 3; i < 6; ++i) m.normals[i] = {0, -1, 0};
    ScalpParams p = small_scalp();
    p.count = 500;
    const StrandSet s = generate_scalp(p, 1, &m).value();
    ASSERT_EQ(s.strand_count(), 500u);
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 r = s.points[s.first[i]];
        ASSERT_TRUE(on_triangle(r, m.positions[0], m.positions[2], m.positions[1], 1e-5f)) << i;
        // Grows up along the +Y normal first.
        ASSERT_GT(s.points[s.first[i] + 1].y, r.y);
    }
}

TEST(Fur, DeterministicAndCounts) {
    const Mesh m = two_triangles();
    FurParams p;
    p.count = 300;
    p.segments = 5;
    const StrandSet a = generate_fur(p, 1, m).value(), b = generate_fur(p, 1, m).value();
    const StrandSet c = generate_fur(p, 2, m).value();
    ASSERT_EQ(a.strand_count(), 300u);
    ASSERT_EQ(a.point_count(), 300u * 6u);
    EXPECT_EQ(a.points, b.points);
    EXPECT_NE(a.points, c.points);
    EXPECT_TRUE(a.thickness.empty() && a.transparency.empty() && a.color.empty());
    EXPECT_TRUE(validate(a, "fur"));
}

TEST(Fur, RootsAreAreaWeighted) {
    const Mesh m = two_triangles();
    FurParams p;
    p.count = 40000;
    p.segments = 1;
    const StrandSet s = generate_fur(p, 17, m).value();
    size_t small = 0, big = 0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 r = s.points[s.first[i]];
        const bool in_small = on_triangle(r, m.positions[0], m.positions[2], m.positions[1], 1e-5f);
        const bool in_big = on_triangle(r, m.positions[3], m.positions[5], m.positions[4], 1e-5f);
        ASSERT_TRUE(in_small != in_big) << "root " << i << " is not on exactly one triangle";
        (in_small ? small : big)++;
    }
    // Expected 1/4 on the small triangle; sigma = sqrt(0.25 * 0.75 / 40000) ~ 0.0022.
    EXPECT_NEAR(double(small) / double(p.count), 0.25, 0.01);
    // Uniform within a triangle: the big triangle has its right angle at (5, 0, 0) and legs of 3 along +x and 2
    // along -z; the part with x >= 6 is similar with ratio 2/3, so x < 6 holds 1 - (2/3)^2 = 5/9 of the area.
    size_t left = 0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 r = s.points[s.first[i]];
        if (r.x >= 5.0f && r.x < 6.0f) ++left;
    }
    EXPECT_NEAR(double(left) / double(big), 5.0 / 9.0, 0.015);
}

TEST(Fur, GrowsAlongNormalAndBends) {
    Mesh m = two_triangles();
    // Tilted vertex normals on the small triangle: the strand follows the interpolated normal, not the face.
    const glm::vec3 tilt = glm::normalize(glm::vec3(1, 1, 0));
    for (int i = 0; i < 3; ++i) m.normals[i] = tilt;
    FurParams p;
    p.count = 400;
    p.segments = 4;
    p.length = 0.1f;
    p.bend = 0.0f;
    const StrandSet s = generate_fur(p, 3, m).value();
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 root = s.points[s.first[i]];
        const glm::vec3 d = s.points[s.first[i + 1] - 1] - root;
        const glm::vec3 n = root.x < 3.0f ? tilt : glm::vec3(0, 1, 0);
        ASSERT_GT(glm::dot(glm::normalize(d), n), 0.9999f) << i;
        const float len = arc_length(s, i);
        ASSERT_GE(len, 0.9f * p.length * 0.999f);
        ASSERT_LE(len, 1.1f * p.length * 1.001f);
    }
    p.bend = 1.0f;
    const StrandSet bent = generate_fur(p, 3, m).value();
    double straight_dy = 0.0, bent_dy = 0.0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        straight_dy += s.points[s.first[i + 1] - 1].y - s.points[s.first[i]].y;
        bent_dy += bent.points[bent.first[i + 1] - 1].y - bent.points[bent.first[i]].y;
    }
    EXPECT_LT(bent_dy, 0.5 * straight_dy);
}

TEST(Fur, MeshWithoutAreaGivesNothing) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // collinear
    m.indices = {0, 1, 2, 0, 1, 7};                 // second triangle has an out-of-range index
    FurParams p;
    const StrandSet s = generate_fur(p, 1, m).value();
    EXPECT_EQ(s.strand_count(), 0u);
    EXPECT_TRUE(validate(s, "fur"));
}

TEST(Grass, DeterministicCountsAndPlacement) {
    GrassParams p;
    p.count = 5000;
    p.segments = 6;
    p.size = {4.0f, 2.0f};
    p.center = {1.0f, 0.25f, -3.0f};
    p.height = 0.3f;
    p.height_jitter = 0.4f;
    p.bend = 0.5f;
    const StrandSet s = generate_grass(p, 21).value();
    EXPECT_EQ(s.points, generate_grass(p, 21).value().points);
    EXPECT_NE(s.points, generate_grass(p, 22).value().points);
    ASSERT_EQ(s.strand_count(), 5000u);
    ASSERT_EQ(s.point_count(), 5000u * 7u);
    float lo = 1e9f, hi = 0.0f;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 root = s.points[s.first[i]];
        const glm::vec3 tip = s.points[s.first[i + 1] - 1];
        ASSERT_EQ(root.y, p.center.y);
        ASSERT_LE(std::abs(root.x - p.center.x), 2.0f);
        ASSERT_LE(std::abs(root.z - p.center.z), 1.0f);
        const float h = tip.y - root.y;
        lo = std::min(lo, h);
        hi = std::max(hi, h);
        const float reach = glm::length(glm::vec2(tip.x - root.x, tip.z - root.z));
        ASSERT_LE(reach, 1.3f * p.bend * h * 1.0001f + 1e-6f);
        ASSERT_GE(reach, 0.7f * p.bend * h * 0.9999f - 1e-6f);
        for (uint32_t k = s.first[i] + 1; k < s.first[i + 1]; ++k) ASSERT_GT(s.points[k].y, s.points[k - 1].y);
    }
    EXPECT_GE(lo, p.height * 0.6f * 0.9999f);
    EXPECT_LE(hi, p.height * 1.4f * 1.0001f);
    EXPECT_LT(lo, p.height * 0.7f);
    EXPECT_GT(hi, p.height * 1.3f);
    // Lean directions cover all azimuths: about a quarter of the blades lean into each quadrant.
    size_t quadrant = 0;
    for (size_t i = 0; i < s.strand_count(); ++i) {
        const glm::vec3 d = s.points[s.first[i + 1] - 1] - s.points[s.first[i]];
        if (d.x > 0 && d.z > 0) ++quadrant;
    }
    EXPECT_NEAR(double(quadrant) / 5000.0, 0.25, 0.025);
}

TEST(StrandHelpers, AppendOffsetsAndAttributes) {
    StrandSet a;
    a.points = {{0, 0, 0}, {1, 0, 0}};
    a.first = {0, 2};
    a.thickness = {1, 2};
    a.color = {glm::vec3(1), glm::vec3(1)};
    StrandSet b;
    b.points = {{5, 0, 0}, {6, 0, 0}, {7, 0, 0}};
    b.first = {0, 1, 3};
    b.thickness = {3, 4, 5};  // b has thickness but no color
    StrandSet dst;
    append(dst, a);  // into an empty set: copies attributes
    EXPECT_EQ(dst.thickness, a.thickness);
    EXPECT_EQ(dst.color, a.color);
    append(dst, b);
    EXPECT_EQ(dst.first, (std::vector<uint32_t>{0, 2, 3, 5}));
    EXPECT_EQ(dst.points.size(), 5u);
    EXPECT_EQ(dst.points[2], glm::vec3(5, 0, 0));
    EXPECT_EQ(dst.thickness, (std::vector<float>{1, 2, 3, 4, 5}));
    EXPECT_TRUE(dst.color.empty());  // only one side had it
    EXPECT_TRUE(validate(dst, "dst"));
    append(dst, StrandSet{});  // nothing to add: unchanged
    EXPECT_EQ(dst.first.size(), 4u);
}

TEST(StrandHelpers, ApplyPlacementScalesThickness) {
    StrandSet s;
    s.points = {{1, 2, 3}, {-1, 0, 1}};
    s.first = {0, 2};
    s.thickness = {0.5f, 0.25f};
    apply_placement(s, 2.0f, {10, 20, 30});
    EXPECT_EQ(s.points[0], glm::vec3(12, 24, 36));
    EXPECT_EQ(s.points[1], glm::vec3(8, 20, 32));
    EXPECT_EQ(s.thickness, (std::vector<float>{1.0f, 0.5f}));
}

TEST(StrandHelpers, ValidateNamesTheField) {
    auto good = [] {
        StrandSet s;
        s.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
        s.first = {0, 1, 3};
        return s;
    };
    ASSERT_TRUE(validate(good(), "s"));
    auto expect = [](const StrandSet& s, const std::string& prefix) {
        auto r = validate(s, "s");
        ASSERT_FALSE(r) << prefix;
        EXPECT_EQ(r.error().message.rfind(prefix, 0), 0u) << r.error().message;
    };
    StrandSet s = good();
    s.first = {0, 2, 1, 3};
    expect(s, "s: first[2]");
    s = good();
    s.first = {1, 3};
    expect(s, "s: first[0]");
    s = good();
    s.first.back() = 2;
    expect(s, "s: first[2]");
    s = good();
    s.points[1].z = std::numeric_limits<float>::quiet_NaN();
    expect(s, "s: points[1].z");
    s = good();
    s.thickness = {1, 1};
    expect(s, "s: thickness");
    s = good();
    s.transparency = {0, 0.5f, 1.5f};
    expect(s, "s: transparency[2]");
    s = good();
    s.color = {glm::vec3(0), glm::vec3(0)};
    expect(s, "s: color");
    s = good();
    s.first.clear();
    expect(s, "s: first");
}

namespace ff {
namespace {

// Within each field's limit, but billions of points together: refused before anything is allocated.
TEST(GeneratorLimits, PointTotalIsBoundedBeforeAllocating) {
    GrassParams g;
    g.count = 10'000'000;
    g.segments = 400;
    auto r = generate_grass(g, 1);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "count x (segments + 1) = 10000000 x 401 = 4010000000 points exceeds the limit of " +
                                     std::to_string(max_generated_points));
    ScalpParams s;
    s.count = 10'000'000;
    s.segments = 1000;
    EXPECT_FALSE(generate_scalp(s, 1, nullptr));
    FurParams f;
    f.count = 10'000'000;
    f.segments = 100;
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
    m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    m.indices = {0, 2, 1};
    EXPECT_FALSE(generate_fur(f, 1, m));
    // Below the limit: generated as before.
    g.count = 1000;
    g.segments = 3;
    auto ok = generate_grass(g, 1);
    ASSERT_TRUE(ok) << ok.error().message;
    EXPECT_EQ(ok->points.size(), 4000u);
}

}  // namespace
}  // namespace ff
