// Rendered-image tests: strand coverage, blending, depth testing, shadows, surface paths, overflow
// and compositing, each checked against an analytic expectation with a stated tolerance.
//
// Most scenes use square_camera with one world unit per pixel, no lights, a black transparent background
// and hair ambient Ka: then a strand fragment's intensity is exactly Ka and the image alpha is the matte.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>
#include <span>

#include "scene/shapes.h"
#include "builders.h"
#include "support.h"
#include "test_support.h"

namespace ff {
namespace {

using test::context;
using test::dump_images;
using test::GpuTest;
using test::render;
using test::square_camera;
using test::GeoBuilder;
using test::line;
using test::matte_scene;
using test::fast_settings;
using test::ground_camera;

constexpr float pi = 3.14159265358979f;

const glm::vec4& px(const FrameImage& img, int x, int y) { return img.rgba[size_t(y) * img.width + size_t(x)]; }

double total_alpha(const FrameImage& img) {
    double s = 0.0;
    for (auto& c : img.rgba) s += c.a;
    return s;
}

double column_alpha(const FrameImage& img, int x) {
    double s = 0.0;
    for (uint32_t y = 0; y < img.height; ++y) s += px(img, x, int(y)).a;
    return s;
}

float max_abs_diff(const FrameImage& a, const FrameImage& b) {
    float m = a.rgba.size() == b.rgba.size() ? 0.0f : INFINITY;
    for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i) {
        glm::vec4 d = glm::abs(a.rgba[i] - b.rgba[i]);
        m = std::max({m, d.r, d.g, d.b, d.a});
    }
    return m;
}

double mean_abs_diff(const FrameImage& a, const FrameImage& b) {
    if (a.rgba.size() != b.rgba.size() || a.rgba.empty()) return INFINITY;
    double s = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        glm::vec4 d = glm::abs(a.rgba[i] - b.rgba[i]);
        s += d.r + d.g + d.b + d.a;
    }
    return s / (4.0 * double(a.rgba.size()));
}

// A quad at z = z0 facing +Z (towards square_camera), half size hs, with its own albedo.
Mesh facing_quad(float z0, float hs, glm::vec3 albedo) {
    Mesh m;
    m.name = "quad";
    m.positions = {{-hs, -hs, z0}, {hs, -hs, z0}, {hs, hs, z0}, {-hs, hs, z0}};
    m.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
    m.indices = {0, 1, 2, 0, 2, 3};
    m.color = albedo;
    return m;
}

// ---------------------------------------------------------------------------------------------------------------
// Coverage
// ---------------------------------------------------------------------------------------------------------------

struct CoverageCase {
    float width;      // projected diameter, pixels
    float angle_deg;  // against the image's x axis
};

class StrandCoverage : public GpuTest, public ::testing::WithParamInterface<CoverageCase> {};

// A straight 16-segment strand through the image centre. In every interior column the strip's area is exactly
// w / cos(angle), so the column's summed alpha must be that.
// Opaque strands at an angle have joint edges crossing pixels: the two segments' fragments then blend as
// 1 - (1 - A1)(1 - A2) < A1 + A2 (the method composites every fragment on its own). That loss is not a
// coverage error, so the 1% check runs on a strand of opacity 1/64, where it is at most 1/256 relative;
// the opaque render must still have no empty or over-covered column.
TEST_P(StrandCoverage, ColumnSumsMatchWidth) {
    const auto [w, angle] = GetParam();
    const uint32_t W = 160, H = 120;
    const float th = angle * pi / 180.0f;
    const glm::vec2 dir(std::cos(th), std::sin(th));
    // 192 units across in x: joints of the horizontal strand at integer x (pixel boundaries), ends outside.
    const float half_len = 96.0f / dir.x;
    const glm::vec3 c(0.0f, 0.3f, 0.0f);  // off the pixel centres on purpose
    const auto pts = line(c - half_len * glm::vec3(dir, 0.0f), c + half_len * glm::vec3(dir, 0.0f), 16);
    const double expected = w / dir.x;

    auto render_with = [&](float transparency) {
        GeoBuilder b;
        b.material(glm::vec3(1.0f));
        b.strand(pts, w, glm::vec3(0.5f), transparency, 0);
        return render(matte_scene(square_camera(W, H, float(W))), b.g, fast_settings());
    };
    const float eps = 1.0f / 64.0f;
    FrameImage opaque = render_with(0.0f);
    FrameImage faint = render_with(1.0f - eps);
    ASSERT_EQ(opaque.rgba.size(), size_t(W) * H);
    ASSERT_EQ(faint.rgba.size(), size_t(W) * H);

    int checked = 0, bad = 0;
    for (int x = 0; x < int(W); ++x) {
        // World column [X, X + 1]; the strip must be well inside the image vertically there.
        const float X = float(x) - 0.5f * float(W);
        const float yc = c.y + std::tan(th) * (X + 0.5f);
        const float reach = 0.5f * w / dir.x + 0.5f * std::tan(th) + 2.0f;
        if (std::abs(yc) + reach > 0.5f * float(H) - 1.0f) continue;
        ++checked;
        const double op = column_alpha(opaque, x), fa = column_alpha(faint, x) / eps;
        // 1% (the faint strand's own blending loss is below 0.4%; half-float coverage adds 0.05%).
        if (std::abs(fa - expected) > 0.01 * expected) {
            ADD_FAILURE() << "faint column " << x << ": sum(alpha)/opacity = " << fa << ", expected " << expected;
            ++bad;
        }
        // Opaque: never more than the area; never less than 3/4 of it (two fragments A1 + A2 <= 1 lose at
        // most A1 A2 <= 1/4 of a pixel, and no more than the column's sum) -- a gap at a joint loses more.
        const double lo = angle == 0.0f ? 0.99 * expected : 0.75 * expected;
        if (op > 1.01 * expected || op < lo) {
            ADD_FAILURE() << "opaque column " << x << ": sum(alpha) = " << op << ", expected " << expected;
            ++bad;
        }
        if (bad > 8) break;
    }
    EXPECT_GT(checked, 60);
    // Ka = 1: premultiplied colour equals alpha (half-float intensity: 1 is exact).
    float worst = 0.0f;
    for (auto& p : opaque.rgba) worst = std::max(worst, std::abs(p.r - p.a));
    EXPECT_LT(worst, 1e-5f);
    if (HasFailure()) std::printf("images in %s\n", dump_images("StrandCoverage", opaque).c_str());
}

INSTANTIATE_TEST_SUITE_P(StrandCoverage, StrandCoverage,
                         ::testing::Values(CoverageCase{0.05f, 0.0f}, CoverageCase{0.3f, 0.0f},
                                           CoverageCase{1.0f, 0.0f}, CoverageCase{3.0f, 0.0f},
                                           CoverageCase{0.05f, 45.0f}, CoverageCase{0.3f, 45.0f},
                                           CoverageCase{1.0f, 45.0f}, CoverageCase{3.0f, 45.0f},
                                           CoverageCase{0.05f, 10.0f}, CoverageCase{0.3f, 10.0f},
                                           CoverageCase{1.0f, 10.0f}, CoverageCase{3.0f, 10.0f}),
                         [](const auto& info) {
                             return "w" + std::to_string(int(info.param.width * 100)) + "_deg" +
                                    std::to_string(int(info.param.angle_deg));
                         });

// A short strand pointing along the view ray covers the disc that is the image of its near end's ball:
// pi (w/2)^2 (the far end's, 1/1000 smaller by perspective, hides behind it; the renderer draws half of
// each, so 0.1% low at most).
class StrandEndOn : public GpuTest {};

TEST_F(StrandEndOn, CoversDisc) {
    for (float w : {1.0f, 3.0f}) {
        for (glm::vec2 at : {glm::vec2(0.0f), glm::vec2(0.3f, -0.2f)}) {
            for (bool root_near : {true, false}) {
                glm::vec3 near_p(at, 0.0f), far_p(at, -1.0f);
                GeoBuilder b;
                b.material(glm::vec3(1.0f));
                auto pts = root_near ? line(near_p, far_p, 1) : line(far_p, near_p, 1);
                b.strand(pts, w, glm::vec3(0.5f), 0.0f, 0);
                FrameImage img = render(matte_scene(square_camera(64, 64, 64.0f)), b.g, fast_settings());
                ASSERT_FALSE(img.rgba.empty());
                const double expected = pi * 0.25 * w * w;
                EXPECT_NEAR(total_alpha(img), expected, 0.02 * expected)
                    << "w " << w << " at (" << at.x << ", " << at.y << ") root " << (root_near ? "near" : "far");
                // The disc is centred: the pixel under it is covered, depth = distance to the near end.
                const int cx = 32 + int(std::floor(at.x)), cy = 31 - int(std::floor(at.y));
                EXPECT_GT(px(img, cx, cy).a, 0.0f);
                EXPECT_NEAR(img.depth[size_t(cy) * 64 + size_t(cx)], 1000.0f, 1.01f);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Blending
// ---------------------------------------------------------------------------------------------------------------

// Random lit strands with per-point colours and hair shadows: the resolve sorts by depth, so the order of the
// strands in the input must not matter (up to float rounding of the same sums: 1e-4).
class StrandOrderIndependence : public GpuTest {};

TEST_F(StrandOrderIndependence, ShuffledStrandsSameImage) {
    struct S {
        std::vector<glm::vec3> pts;
        std::vector<glm::vec3> colors;
        float thickness, transparency;
        uint32_t mat;
    };
    std::mt19937 rng(7);
    auto U = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
    std::vector<S> strands;
    for (int i = 0; i < 200; ++i) {
        S s;
        glm::vec3 p(U(-40, 40), U(-40, 40), U(-20, 20));
        glm::vec3 d = glm::normalize(glm::vec3(U(-1, 1), U(-1, 1), U(-0.5f, 0.5f)));
        float step = U(3, 6);
        for (int k = 0; k <= 8; ++k) {
            s.pts.push_back(p);
            s.colors.push_back(glm::vec3(U(0, 1), U(0, 1), U(0, 1)));
            d = glm::normalize(d + glm::vec3(U(-0.3f, 0.3f), U(-0.3f, 0.3f), U(-0.3f, 0.3f)));
            p += step * d;
        }
        s.thickness = U(0.3f, 2.0f);
        s.transparency = U(0.0f, 0.5f);
        s.mat = uint32_t(i % 3);
        strands.push_back(std::move(s));
    }
    auto build = [&](const std::vector<size_t>& order) {
        GeoBuilder b;
        b.material(glm::vec3(0.05f), glm::vec3(0.3f), 20.0f);
        b.material(glm::vec3(0.1f, 0.0f, 0.05f), glm::vec3(0.1f), 60.0f);
        b.material(glm::vec3(0.0f), glm::vec3(0.5f), 10.0f);
        for (size_t i : order) {
            const S& s = strands[i];
            size_t first = b.g.strands.points.size();
            b.strand(s.pts, s.thickness, glm::vec3(0.0f), s.transparency, s.mat);
            for (size_t k = 0; k < s.colors.size(); ++k) b.g.strands.color[first + k] = s.colors[k];
        }
        return b.g;
    };
    Scene scene = matte_scene(square_camera(96, 96, 96.0f));
    LightDesc key;
    key.direction = glm::normalize(glm::vec3(1.0f, -1.0f, -1.0f));
    LightDesc spot;
    spot.type = LightType::spot;
    spot.position = glm::vec3(-60.0f, 80.0f, 80.0f);
    spot.direction = glm::normalize(-spot.position);
    spot.cone_deg = 35.0f;
    spot.intensity = 0.7f;
    scene.lights = {key, spot};

    std::vector<size_t> order(strands.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::vector<size_t> shuffled = order;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    std::vector<size_t> reversed(shuffled.rbegin(), shuffled.rend());
    for (Visibility v : {Visibility::mask, Visibility::independent, Visibility::lists}) {
        SCOPED_TRACE(v == Visibility::mask ? "mask" : v == Visibility::independent ? "independent" : "lists");
        RenderSettings rs = fast_settings();
        rs.visibility = v;
        FrameStats st;
        FrameImage a = render(scene, build(order), rs, &st);
        FrameImage b = render(scene, build(shuffled), rs);
        FrameImage c = render(scene, build(reversed), rs);
        ASSERT_FALSE(a.rgba.empty());
        // The strands overlap: over twice as many fragments as covered pixels (all translucent: the masks hide
        // nothing, and every fragment is resolved).
        size_t covered = 0;
        for (const auto& p : a.rgba) covered += p.a > 0.0f;
        EXPECT_GT(st.fragments, 2 * covered) << "the strands should overlap";
        if (v == Visibility::lists) EXPECT_GT(st.max_list, 4u) << "the strands should overlap";
        EXPECT_EQ(st.pixel_overflow, 0u);
        EXPECT_GT(total_alpha(a), 500.0);
        EXPECT_LE(max_abs_diff(a, b), 1e-4f);
        EXPECT_LE(max_abs_diff(a, c), 1e-4f);
        if (HasFailure()) std::printf("images in %s\n", dump_images("StrandOrderIndependence", b, &a).c_str());
    }
}

// Three half-pixel-wide strands at the same screen position and different depths (each scaled along the view
// rays so that their footprints coincide): every pixel of the row has A = 1/2 from each, and Eq. 13.5
// (independent coverage, front to back on the tiles or back to front in the lists) over a transparent black
// background gives
//   rgb = A I_near + (1 - A) A I_mid + (1 - A)^2 A I_far,  alpha = 1 - (1 - A)^3,
// while with masks the near strand hides exactly the half of the pixel that the two behind it cover:
//   rgb = A I_near, alpha = A.
class StrandThreeLayers : public GpuTest {};

GeoBuilder three_layers() {
    GeoBuilder b;
    const glm::vec3 eye(0.0f, 0.0f, 1000.0f);
    const glm::vec3 colors[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // near, mid, far
    for (int k : {1, 2, 0}) {  // not in depth order on purpose
        const float f = (1000.0f + 5.0f * float(k)) / 1000.0f;
        auto pts = line(glm::vec3(-48.0f, -0.5f, 0.0f), glm::vec3(48.0f, -0.5f, 0.0f), 8);  // row 32's centre
        for (auto& p : pts) p = eye + (p - eye) * f;
        b.strand(pts, 0.5f * f, glm::vec3(0.5f), 0.0f, b.material(colors[k]));
    }
    return b;
}

TEST_F(StrandThreeLayers, BlendsBackToFront) {
    GeoBuilder b = three_layers();
    for (Visibility v : {Visibility::independent, Visibility::lists, Visibility::mask}) {
        SCOPED_TRACE(v == Visibility::mask ? "mask" : v == Visibility::independent ? "independent" : "lists");
        RenderSettings rs = fast_settings();
        rs.visibility = v;
        FrameStats st;
        FrameImage img = render(matte_scene(square_camera(64, 64, 64.0f)), b.g, rs, &st);
        ASSERT_FALSE(img.rgba.empty());
        const glm::vec4 expected = v == Visibility::mask ? glm::vec4(0.5f, 0.0f, 0.0f, 0.5f)
                                                         : glm::vec4(0.5f, 0.25f, 0.125f, 0.875f);
        for (int x = 4; x < 60; ++x) {
            glm::vec4 p = px(img, x, 32);
            for (int i = 0; i < 4; ++i) ASSERT_NEAR(p[i], expected[i], 1e-3f) << "pixel (" << x << ", 32) channel " << i;
            EXPECT_EQ(px(img, x, 31).a, 0.0f);
            EXPECT_EQ(px(img, x, 33).a, 0.0f);
        }
        if (v == Visibility::mask) EXPECT_GT(st.hidden, 2u * 56u) << "the two strands behind are hidden";
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Depth test against the hairless surfaces
// ---------------------------------------------------------------------------------------------------------------

class StrandDepthTest : public GpuTest {};

TEST_F(StrandDepthTest, HiddenBehindAndBlendedInFront) {
    const glm::vec3 albedo(0.25f, 0.5f, 0.75f), ka(1.0f, 0.5f, 0.0f);
    auto scene_for = [&] {
        Scene s = matte_scene(square_camera(64, 64, 64.0f));
        s.ambient = glm::vec3(1.0f);  // no lights: the plane's colour is its albedo
        return s;
    };
    auto geo_for = [&](float plane_z) {
        GeoBuilder b;
        b.mesh(facing_quad(plane_z, 40.0f, albedo));
        const uint32_t m = b.material(ka);
        b.strand(line({-48, -0.5f, 0}, {48, -0.5f, 0}, 8), 0.5f, glm::vec3(0.3f), 0.0f, m);   // row 32, A = 1/2
        b.strand(line({-48, 10.5f, 0}, {48, 10.5f, 0}, 8), 3.0f, glm::vec3(0.3f), 0.0f, m);   // rows 20-22 A = 1
        return b.g;
    };
    RenderSettings hairless = fast_settings();
    hairless.hair = false;

    // Plane behind the strands: pixel = (1 - A) B + A I.
    {
        Scene s = scene_for();
        SceneGeometry g = geo_for(-5.0f);
        FrameImage img = render(s, g, fast_settings());
        FrameImage bare = render(s, g, hairless);
        ASSERT_FALSE(img.rgba.empty());
        ASSERT_FALSE(bare.rgba.empty());
        const glm::vec4 B(albedo, 1.0f), I(ka, 1.0f);
        for (int x = 4; x < 60; ++x) {
            EXPECT_LT(glm::length(bare.rgba[32 * 64 + x] - B), 1e-5f);
            glm::vec4 half = 0.5f * B + 0.5f * I;
            for (int i = 0; i < 4; ++i) {
                EXPECT_NEAR(px(img, x, 32)[i], half[i], 1e-3f) << "x " << x;
                EXPECT_NEAR(px(img, x, 21)[i], I[i], 1e-3f) << "x " << x;
                EXPECT_NEAR(px(img, x, 40)[i], B[i], 1e-6f) << "x " << x;
            }
            // Depth = distance along the pixel-centre ray: the strand (z = 0) in front of the plane (z = -5).
            const float X = float(x) - 31.5f;
            // Tolerance 0.02: the distance varies by X / 1000 per unit across the pixel (up to 0.014 here), and a
            // pixel on a joint takes the nearer of its two segments' fragments.
            EXPECT_NEAR(img.depth[32 * 64 + x], std::sqrt(X * X + 0.25f + 1e6f), 0.02f);
            EXPECT_NEAR(img.depth[40 * 64 + x], 1.005f * std::sqrt(X * X + 72.25f + 1e6f), 0.02f);
        }
    }
    // Plane in front of the strands: the strands add nothing.
    {
        Scene s = scene_for();
        SceneGeometry g = geo_for(5.0f);
        FrameStats st;
        FrameImage img = render(s, g, fast_settings(), &st);
        FrameImage bare = render(s, g, hairless);
        ASSERT_FALSE(img.rgba.empty());
        EXPECT_LE(max_abs_diff(img, bare), 1e-6f);
        EXPECT_EQ(st.fragments, 0u);
        // Rejected by a depth test: per fragment (the lists), or with the tiles already in binning (each tile's
        // segments wholly behind its farthest surface).
        EXPECT_GT(st.depth_culled + st.entries_occluded, 0u);
        if (HasFailure()) std::printf("images in %s\n", dump_images("StrandDepthTest", img, &bare).c_str());
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Shadows
// ---------------------------------------------------------------------------------------------------------------

// A horizontal strand 10 units over the ground, light at 45 degrees travelling towards +Z and down (from
// straight above the strand would hide its own shadow from the top-down camera): the shadow falls 10 units
// further along +Z, and the rest of the plane is lit: albedo (ambient + L cos 45).
class ShadowStrandOnPlane : public GpuTest {};

TEST_F(ShadowStrandOnPlane, ShadowUnderStrand) {
    const uint32_t W = 128, H = 96;
    const glm::vec3 albedo(0.5f, 0.6f, 0.7f);
    GeoBuilder b;
    Scene s = test::lit_ground(W, H, albedo, {140.0f, 110.0f}, b);
    const float zs = -20.5f, h = 10.0f;
    b.strand(line({-70, h, zs}, {70, h, zs}, 14), 3.0f, glm::vec3(0.5f), 0.0f, b.material(glm::vec3(1.0f)));
    RenderSettings rs = fast_settings();
    rs.shadow_res = 512;
    FrameImage img = render(s, b.g, rs);
    ASSERT_FALSE(img.rgba.empty());

    // Shadow centre z = zs + h = -10.5: pixel row (z + H/2) - 0.5 = 37.
    const int shadow_row = 37;
    const float lit = albedo.g * (0.1f + std::sqrt(0.5f)), dark = albedo.g * 0.1f;
    int bad = 0;
    for (int x = 24; x < 104 && bad < 8; ++x) {
        // The shadow's centre is the darkening's centroid (its core is flat where no light passes: the row of
        // the darkest value is then any of the core's).
        float v = INFINITY;
        double sum = 0.0, moment = 0.0;
        for (int y = 32; y < int(H); ++y) {  // below the strand's own image (rows 26-29)
            const float g = px(img, x, y).g;
            v = std::min(v, g);
            sum += std::max(0.0f, lit - g);
            moment += double(y) * std::max(0.0f, lit - g);
        }
        const double centre = sum > 0.0 ? moment / sum : -1.0;
        if (std::abs(centre - shadow_row) > 1.0) {
            ADD_FAILURE() << "column " << x << ": shadow centre at row " << centre << ", expected " << shadow_row << " +-1";
            ++bad;
        }
        // Most of the light blocked in the core of a 4.2-unit-wide shadow.
        if (!(v < dark + 0.5f * (lit - dark))) {
            ADD_FAILURE() << "column " << x << ": shadow core " << v << ", dark " << dark << ", lit " << lit;
            ++bad;
        }
        for (int y : {0, 10, 20, 48, 60, 80, 95}) {
            for (int i = 0; i < 3; ++i) {
                const float e = albedo[i] * (0.1f + std::sqrt(0.5f));
                if (std::abs(px(img, x, y)[i] - e) > 1e-4f) {
                    ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << i << " = " << px(img, x, y)[i]
                                  << ", lit value " << e;
                    ++bad;
                }
            }
        }
    }
    if (HasFailure()) std::printf("images in %s\n", dump_images("ShadowStrandOnPlane", img).c_str());
}

// An isolated straight strand is in the hair shadow map at its own depth; the hair depth bias must keep it from
// shadowing itself: strand pixels with hair shadows on equal those with them off (1e-3).
class ShadowSelfShadowIsolated : public GpuTest {};

TEST_F(ShadowSelfShadowIsolated, NoSelfShadow) {
    for (glm::vec3 dir : {glm::vec3(1.0f, 0.0f, 0.0f), glm::normalize(glm::vec3(1.0f, -1.0f, 0.0f)),
                          glm::normalize(glm::vec3(1.0f, 0.0f, -1.0f))}) {
        Scene s = matte_scene(square_camera(64, 64, 64.0f));
        LightDesc l;
        l.direction = dir;
        s.lights = {l};
        GeoBuilder b;
        b.strand(line({0.5f, -40, 0}, {0.5f, 40, 0}, 8), 1.5f, glm::vec3(0.8f, 0.6f, 0.4f), 0.0f,
                 b.material(glm::vec3(0.05f), glm::vec3(0.3f), 40.0f));
        RenderSettings on = fast_settings(), off = fast_settings();
        off.hair_shadows = false;
        FrameImage a = render(s, b.g, on), c = render(s, b.g, off);
        ASSERT_FALSE(a.rgba.empty());
        ASSERT_FALSE(c.rgba.empty());
        int strand_px = 0;
        float worst = 0.0f, brightest = 0.0f;
        for (size_t i = 0; i < a.rgba.size(); ++i) {
            if (c.rgba[i].a <= 0.0f) continue;
            ++strand_px;
            glm::vec4 d = glm::abs(a.rgba[i] - c.rgba[i]);
            worst = std::max({worst, d.r, d.g, d.b, d.a});
            brightest = std::max(brightest, c.rgba[i].r / c.rgba[i].a);
        }
        EXPECT_GT(strand_px, 60);
        EXPECT_GT(brightest, 0.3f) << "the strand should be lit well above its ambient 0.05";
        EXPECT_LE(worst, 1e-3f) << "light direction (" << dir.x << ", " << dir.y << ", " << dir.z << ")";
    }
}

// A sphere of radius R at height h over the ground, a directional light at 45 degrees: a ground point p is in
// the geometric shadow iff the ray p + t l (t > 0) passes within R of the centre. Points at least 2.5 units
// inside that cylinder are ambient only; points 2.5 units outside are fully lit (the margin covers PCF, the
// normal offset, a few 0.46-unit texels and the sphere's tessellation).
class ShadowMeshOnMesh : public GpuTest, public ::testing::WithParamInterface<SurfacePath> {};

TEST_P(ShadowMeshOnMesh, SphereShadowOnPlane) {
    if (GetParam() == SurfacePath::rayquery && !context().has_ray_query)
        GTEST_SKIP() << "device has no ray queries";
    const uint32_t W = 128, H = 128;
    const float R = 12.0f, h = 30.0f;
    const glm::vec3 albedo(0.5f, 0.6f, 0.7f), C(0.0f, h, 0.0f);
    GeoBuilder b;
    Scene s = test::lit_ground(W, H, albedo, {160.0f, 160.0f}, b);
    Mesh sphere = make_sphere(R, 48);
    apply_placement(sphere, 1.0f, C);
    b.mesh(sphere);
    RenderSettings rs = fast_settings();
    rs.shadow_res = 512;
    rs.surfaces = GetParam();
    FrameStats st;
    FrameImage img = render(s, b.g, rs, &st);
    ASSERT_FALSE(img.rgba.empty());
    // auto: ray queries on a GPU that has them; the BVH elsewhere, lavapipe included (README "Surfaces").
    const bool auto_rq = context().has_ray_query && context().properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU;
    const bool rq = GetParam() == SurfacePath::rayquery || (GetParam() == SurfacePath::automatic && auto_rq);
    EXPECT_EQ(st.surface_path, rq ? "rayquery" : "bvh");

    const glm::vec3 to_light = -s.lights[0].direction;
    const float margin = 2.5f;
    int inside = 0, outside = 0, bad = 0;
    for (int y = 0; y < int(H) && bad < 10; ++y) {
        for (int x = 0; x < int(W) && bad < 10; ++x) {
            glm::vec3 p(-0.5f * float(W) + float(x) + 0.5f, 0.0f, -0.5f * float(H) + float(y) + 0.5f);
            if (p.x * p.x + p.z * p.z < (R + 3.0f) * (R + 3.0f)) continue;  // the sphere hides the plane
            glm::vec3 cp = C - p;
            float along = glm::dot(cp, to_light);
            float dist = along > 0.0f ? glm::length(cp - along * to_light) : INFINITY;
            glm::vec3 expected;
            if (dist < R - margin) {
                expected = albedo * 0.1f;
                ++inside;
            } else if (dist > R + margin) {
                expected = albedo * (0.1f + std::sqrt(0.5f));
                ++outside;
            } else {
                continue;
            }
            glm::vec4 v = px(img, x, y);
            if (glm::length(glm::vec3(v) - expected) > 1e-3f || std::abs(v.a - 1.0f) > 1e-6f) {
                ADD_FAILURE() << "pixel (" << x << ", " << y << ") = (" << v.r << ", " << v.g << ", " << v.b
                              << "), expected (" << expected.r << ", " << expected.g << ", " << expected.b << ") "
                              << (dist < R ? "shadowed" : "lit");
                ++bad;
            }
        }
    }
    EXPECT_GT(inside, 300);
    EXPECT_GT(outside, 5000);
    if (HasFailure()) std::printf("images in %s\n", dump_images("ShadowMeshOnMesh", img).c_str());
}

INSTANTIATE_TEST_SUITE_P(ShadowMeshOnMesh, ShadowMeshOnMesh,
                         ::testing::Values(SurfacePath::bvh, SurfacePath::rayquery, SurfacePath::automatic),
                         [](const auto& info) {
                             return info.param == SurfacePath::bvh ? "bvh" : info.param == SurfacePath::rayquery ? "rayquery" : "auto";
                         });

// ---------------------------------------------------------------------------------------------------------------
// Surface paths, overflow, compositing
// ---------------------------------------------------------------------------------------------------------------

// The compute BVH and ray queries trace the same triangles: images agree to within 1/255 on average.
class RenderSurfacePathsAgree : public GpuTest {};

TEST_F(RenderSurfacePathsAgree, BvhMatchesRayQuery) {
    if (!context().has_ray_query) GTEST_SKIP() << "device has no ray queries";
    Scene s = test::surface_scene({0.0f, 2.0f, 6.0f}, {0.0f, 0.6f, 0.0f}, 128, 96);
    s.lights[0].intensity = 0.6f;
    LightDesc spot;
    spot.type = LightType::spot;
    spot.position = glm::vec3(2.0f, 4.0f, 2.0f);
    spot.direction = glm::normalize(-spot.position);
    spot.cone_deg = 30.0f;
    s.lights.push_back(spot);

    GeoBuilder b;
    Mesh plane = make_plane({8.0f, 8.0f});
    b.mesh(plane);
    Mesh sphere = make_sphere(0.6f, 32);
    sphere.color = glm::vec3(0.9f, 0.3f, 0.2f);
    apply_placement(sphere, 1.0f, glm::vec3(-0.9f, 0.6f, 0.0f));
    b.mesh(sphere);

    const std::filesystem::path teapot = test::data_dir() / "teapot.gltf";
    if (std::filesystem::exists(teapot)) {
        Scene ts;
        MeshDesc md;
        md.kind = ShapeKind::file;
        md.file = teapot;
        ts.meshes = {md};
        auto loaded = load_geometry(ts);
        ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
        for (Mesh& m : loaded->meshes) {
            // Scale to 1.2 units across, standing on the ground to the right of the sphere.
            Bounds bb = loaded->bounds;
            float k = 1.2f / std::max({bb.extent().x, bb.extent().y, bb.extent().z});
            glm::vec3 c = bb.center() * k;
            apply_placement(m, k, glm::vec3(0.9f, 0.0f, 0.0f) - glm::vec3(c.x, bb.lo.y * k, c.z));
            b.mesh(m);
        }
    } else {
        std::printf("%s not found: comparing without the teapot\n", teapot.c_str());
    }
    RenderSettings bvh = fast_settings(), rq = fast_settings();
    bvh.surfaces = SurfacePath::bvh;
    rq.surfaces = SurfacePath::rayquery;
    FrameImage a = render(s, b.g, bvh), c = render(s, b.g, rq);
    ASSERT_FALSE(a.rgba.empty());
    ASSERT_FALSE(c.rgba.empty());
    EXPECT_GT(total_alpha(a), 0.5 * 128 * 96);
    EXPECT_LT(mean_abs_diff(a, c), 1.0 / 255.0);
    if (HasFailure()) std::printf("images in %s\n", dump_images("RenderSurfacePathsAgree", a, &c).c_str());
}

// Surface supersampling at edges only (surface_edges.comp): a red sphere on a grey plane, in front of the
// background, lit by one directional light. Every pixel the full 4x4 supersampling leaves partly covered (the
// sphere's and the plane's silhouettes against the background) is an edge pixel and gets exactly the full
// image's samples; the pixels left at one sample are those with a uniform neighbourhood, and differ from the
// full image by little; and they are most of the image.
class SurfaceEdges : public GpuTest {};

TEST_F(SurfaceEdges, RefinedWhereTheFullSupersamplingDiffers) {
    Scene s = test::surface_scene({0.0f, 1.2f, 4.0f}, {0.0f, 0.5f, 0.0f}, 160, 120);
    GeoBuilder b;
    Mesh plane = make_plane({3.0f, 3.0f});
    b.mesh(plane);
    Mesh sphere = make_sphere(0.5f, 48);
    sphere.color = glm::vec3(0.9f, 0.3f, 0.2f);
    apply_placement(sphere, 1.0f, glm::vec3(0.0f, 0.5f, 0.0f));
    b.mesh(sphere);
    RenderSettings one = fast_settings(), edges = fast_settings(), all = fast_settings();
    one.surface_spp = 1;
    edges.surface_spp = all.surface_spp = 4;
    all.surface_aa = SurfaceAa::all;
    FrameStats st_one, st_edges, st_all;
    const FrameImage a1 = render(s, b.g, one, &st_one), ae = render(s, b.g, edges, &st_edges),
                     aa = render(s, b.g, all, &st_all);
    const size_t pixels = size_t(s.camera.width) * s.camera.height;
    EXPECT_EQ(st_one.surface_refined, 0u);
    EXPECT_EQ(st_all.surface_refined, pixels);
    size_t partial = 0, same_as_one = 0;
    double worst = 0.0;
    for (size_t i = 0; i < pixels; ++i) {
        const glm::vec4 e = ae.rgba[i], f = aa.rgba[i];
        if (f.a > 0.01f && f.a < 0.99f) {
            ++partial;
            EXPECT_EQ(e, f) << "pixel " << i % s.camera.width << ", " << i / s.camera.width << " (a silhouette)";
        }
        if (e == a1.rgba[i]) {
            ++same_as_one;
            for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(e[c] - f[c])));
        }
    }
    EXPECT_GT(partial, 100u) << "the silhouettes cross the image";
    EXPECT_GE(st_edges.surface_refined, partial);
    EXPECT_LT(st_edges.surface_refined, pixels / 5) << "edges are a small part of the image";
    EXPECT_GE(same_as_one, pixels - st_edges.surface_refined);
    EXPECT_LT(worst, 0.03) << "a one-sample pixel with a uniform neighbourhood against its 16 samples";
    if (HasFailure()) std::printf("images in %s\n", dump_images("SurfaceEdges", ae, &aa).c_str());
}

// The per-pixel lists: 400 single-segment strands (no joints, so no two fragments share a depth and the kept
// set is unique) over a 64x64 image: ~50k fragments against a 64 KiB pool (4096 fragments) and lists longer
// than 4.
//  - Banding re-renders the same lists band by band: identical to a big pool with the same max_per_pixel (1e-5).
//  - The tail merge keeps the exact transmittance and approximates only the colour of the merged layers: with
//    Ka uniform in [0, 1] the mean absolute difference against exact sorting (max_per_pixel 128, the limit) is
//    below 0.01 (measured 0.006 on lavapipe, with 89% of the pixels merged).
class StrandOverflow : public GpuTest {};

TEST_F(StrandOverflow, BandsAndTailMerge) {
    std::mt19937 rng(11);
    auto U = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
    GeoBuilder b;
    for (int i = 0; i < 400; ++i) {
        glm::vec3 p(U(-32, 32), U(-32, 32), U(-20, 20));
        float a = U(0, 2 * pi);
        glm::vec3 d(std::cos(a), std::sin(a), U(-0.3f, 0.3f));
        b.strand(line(p - 25.0f * d, p + 25.0f * d, 1), U(0.5f, 1.5f), glm::vec3(0.5f), 0.0f,
                 b.material(glm::vec3(U(0, 1), U(0, 1), U(0, 1))));
    }
    Scene s = matte_scene(square_camera(64, 64, 64.0f));
    RenderSettings tiny = fast_settings(), big4 = fast_settings(), exact = fast_settings();
    // The node pool's bands and tail merge (the tiles' bands: Visibility_.BandsAndOverflowAreCounted).
    for (RenderSettings* rs : {&tiny, &big4, &exact}) rs->visibility = Visibility::lists;
    tiny.fragment_budget = 64 << 10;
    tiny.max_per_pixel = 4;
    big4.max_per_pixel = 4;
    big4.fragment_budget = 64ull << 20;
    exact.max_per_pixel = 128;
    exact.fragment_budget = 64ull << 20;
    FrameStats st_tiny, st_big, st_exact;
    FrameImage t = render(s, b.g, tiny, &st_tiny);
    FrameImage g4 = render(s, b.g, big4, &st_big);
    FrameImage e = render(s, b.g, exact, &st_exact);
    ASSERT_FALSE(t.rgba.empty());
    ASSERT_FALSE(g4.rgba.empty());
    ASSERT_FALSE(e.rgba.empty());
    EXPECT_GT(st_exact.fragments, 4096u * 4) << "the scene must overflow the tiny pool";
    EXPECT_GT(st_tiny.bands, 1u);
    EXPECT_GT(st_tiny.retries, 0u);
    EXPECT_EQ(st_tiny.pool_overflow, 0u);
    EXPECT_EQ(st_tiny.fragments, st_exact.fragments);
    EXPECT_GT(st_tiny.pixel_overflow, 0u);
    EXPECT_EQ(st_tiny.pixel_overflow, st_big.pixel_overflow);
    EXPECT_EQ(st_exact.pixel_overflow, 0u);
    EXPECT_EQ(st_big.bands, 1u);
    EXPECT_LE(max_abs_diff(t, g4), 1e-5f);
    const double mad = mean_abs_diff(t, e);
    EXPECT_LT(mad, 0.01);
    // Alpha is exact under the merge (1 - prod(1 - A) either way), up to float rounding.
    float alpha_diff = 0.0f;
    for (size_t i = 0; i < t.rgba.size(); ++i) alpha_diff = std::max(alpha_diff, std::abs(t.rgba[i].a - e.rgba[i].a));
    EXPECT_LT(alpha_diff, 1e-4f);
    std::printf("overflow: %u bands, %u retries, %llu pixels merged, mean |diff| vs exact %.5f\n", st_tiny.bands,
                st_tiny.retries, (unsigned long long)st_tiny.pixel_overflow, mad);
    if (HasFailure()) std::printf("images in %s\n", dump_images("StrandOverflow", t, &g4).c_str());
}

// Premultiplied "over" the background: empty pixels are the premultiplied background, opaque surfaces hide it,
// a half-covered strand pixel is A I + (1 - A) bg, and the three layers let (1 - A)^3 of it through (masks:
// 1 - A, the two behind being hidden).
class RenderCompositeOver : public GpuTest {};

TEST_F(RenderCompositeOver, PremultipliedBackground) {
    Scene s = matte_scene(square_camera(64, 64, 64.0f));
    s.background = glm::vec4(0.2f, 0.4f, 0.6f, 0.5f);
    const glm::vec4 bg(0.1f, 0.2f, 0.3f, 0.5f);
    {
        // Nothing at all in the scene.
        FrameImage img = render(s, SceneGeometry{}, fast_settings());
        ASSERT_EQ(img.rgba.size(), 64u * 64u);
        for (auto& p : img.rgba) ASSERT_LT(glm::length(p - bg), 1e-6f);
        for (float d : img.depth) ASSERT_TRUE(std::isinf(d) && d > 0.0f);
    }
    GeoBuilder b = three_layers();
    Mesh quad = facing_quad(-5.0f, 8.0f, glm::vec3(0.5f));
    for (auto& p : quad.positions) p += glm::vec3(20.0f, 20.0f, 0.0f);  // pixels 44-59, rows 4-19
    b.mesh(quad);
    s.ambient = glm::vec3(1.0f);
    for (Visibility v : {Visibility::independent, Visibility::mask}) {
        SCOPED_TRACE(v == Visibility::mask ? "mask" : "independent");
        RenderSettings rs = fast_settings();
        rs.visibility = v;
        FrameImage img = render(s, b.g, rs);
        ASSERT_FALSE(img.rgba.empty());
        EXPECT_LT(glm::length(px(img, 2, 60) - bg), 1e-6f);
        EXPECT_LT(glm::length(px(img, 50, 10) - glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)), 1e-5f);
        // Independent: (1 - A)^3 of the background through the three layers; mask: 1 - A through the near one.
        const glm::vec4 expected = v == Visibility::mask ? glm::vec4(0.5f, 0.0f, 0.0f, 0.5f) + 0.5f * bg
                                                         : glm::vec4(0.5f, 0.25f, 0.125f, 0.875f) + 0.125f * bg;
        for (int x = 4; x < 40; ++x)
            for (int i = 0; i < 4; ++i) EXPECT_NEAR(px(img, x, 32)[i], expected[i], 1e-3f) << "x " << x << " ch " << i;
    }
}

}  // namespace
}  // namespace ff
