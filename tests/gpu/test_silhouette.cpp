// Strand silhouettes against exact analytic areas at realistic scales: both the blending method and
// the brute-force reference (--method raytrace) must cover exactly the image of a round strand.
//
// The image of a cone frustum (a cylinder when its radii are equal) seen from the eye E is the wedge
// between the images of its two tangent planes through E. With both ends of a strand outside the view
// the strand's covered area in the image is that wedge clipped to the image rectangle: two half-planes
// in pixel coordinates, clipped and measured here in double precision. A plane through E tangent to
// the cone along a generator has unit normal n with
//   n . t = sin(beta),  n . (A0 - E) = r0 cos(beta),   tan(beta) = (r1 - r0) / length,
// (the cone's axis points lie at distance r(s) cos(beta) from it), two solutions, and the strand lies on
// the side n . x >= 0 of both.
//
// Scenes: a fan of single-segment strands from an apex left of the image (they never overlap inside it,
// so the image's total alpha is the sum of their areas), one width class per render, no lights, no
// meshes, alpha = coverage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "builders.h"
#include "support.h"

namespace ff {
namespace {

using test::GeoBuilder;
using test::GpuTest;
using test::matte_scene;
using test::render;

struct FanCase {
    const char* name;
    float fov_deg;
    float distance;    // view depth of the fan's apex end
    float far_ratio;   // view depth of the far end / distance (1: parallel to the image plane)
    float taper;       // far-end diameter / apex-end diameter
    glm::vec3 eye;     // the eye (away from the origin: its float rounding is part of the test)
};

// Camera frame as frame_constants.cpp builds it (double).
struct Frame {
    glm::dvec3 eye, f, r, u;
    double tan_half, aspect;
    uint32_t w, h;
    glm::dvec3 ray(double px, double py) const {  // unnormalised direction through pixel point (px, py)
        double nx = 2.0 * px / double(w) - 1.0, ny = 1.0 - 2.0 * py / double(h);
        return f + nx * tan_half * aspect * r + ny * tan_half * u;
    }
    glm::dvec3 point(double px, double py, double z) const {  // at view depth z
        glm::dvec3 d = ray(px, py);
        return eye + d * (z / glm::dot(d, f));
    }
};

Frame frame_of(const CameraDesc& c) {
    Frame fr;
    fr.eye = glm::dvec3(c.eye);
    fr.f = glm::normalize(glm::dvec3(c.target) - fr.eye);
    fr.r = glm::normalize(glm::cross(fr.f, glm::dvec3(c.up)));
    fr.u = glm::cross(fr.r, fr.f);
    fr.tan_half = std::tan(double(c.fov_y_deg) * M_PI / 360.0);
    fr.aspect = double(c.width) / double(c.height);
    fr.w = c.width;
    fr.h = c.height;
    return fr;
}

// Polygon clipped to the half-plane a.x + b.y + c >= 0 (Sutherland-Hodgman, one plane).
std::vector<glm::dvec2> clip(const std::vector<glm::dvec2>& poly, glm::dvec3 plane) {
    std::vector<glm::dvec2> out;
    auto side = [&](glm::dvec2 p) { return plane.x * p.x + plane.y * p.y + plane.z; };
    for (size_t i = 0; i < poly.size(); ++i) {
        glm::dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
        double sp = side(p), sq = side(q);
        if (sp >= 0.0) out.push_back(p);
        if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    return out;
}

double area(const std::vector<glm::dvec2>& poly) {
    double a = 0.0;
    for (size_t i = 0; i < poly.size(); ++i) {
        glm::dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * std::abs(a);
}

// Exact image area of the lateral surface of the cone frustum a (radius ra) -> b (radius rb), clipped to
// the image; both ends must be outside the image.
double silhouette_area(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb) {
    const double len = glm::length(b - a);
    const glm::dvec3 t = (b - a) / len;
    const double beta = std::atan((rb - ra) / len);
    const glm::dvec3 w0 = a - fr.eye;
    const double e = glm::dot(w0, t);
    const glm::dvec3 perp = w0 - e * t;
    const double D = glm::length(perp);
    const glm::dvec3 u = perp / D, v = glm::cross(t, u);
    const double sa = std::sin(beta), sb = (ra * std::cos(beta) - e * std::sin(beta)) / D;
    const double sc = std::sqrt(1.0 - sa * sa - sb * sb);
    std::vector<glm::dvec2> poly = {{0.0, 0.0}, {double(fr.w), 0.0}, {double(fr.w), double(fr.h)}, {0.0, double(fr.h)}};
    for (double sign : {1.0, -1.0}) {
        const glm::dvec3 n = sa * t + sb * u + sign * sc * v;
        // n . ray(px, py) is affine in (px, py).
        const glm::dvec3 o = fr.ray(0.0, 0.0), dx = fr.ray(1.0, 0.0) - o, dy = fr.ray(0.0, 1.0) - o;
        poly = clip(poly, glm::dvec3(glm::dot(n, dx), glm::dot(n, dy), glm::dot(n, o)));
    }
    return area(poly);
}

// Exact per-pixel coverage of the same wedge (the strand's image), added into cov (w x h, row 0 at the top).
void add_silhouette_coverage(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb, std::vector<double>& cov) {
    const double len = glm::length(b - a);
    const glm::dvec3 t = (b - a) / len;
    const double beta = std::atan((rb - ra) / len);
    const glm::dvec3 w0 = a - fr.eye;
    const double e = glm::dot(w0, t);
    const glm::dvec3 perp = w0 - e * t;
    const double D = glm::length(perp);
    const glm::dvec3 u = perp / D, v = glm::cross(t, u);
    const double sa = std::sin(beta), sb = (ra * std::cos(beta) - e * std::sin(beta)) / D;
    const double sc = std::sqrt(1.0 - sa * sa - sb * sb);
    glm::dvec3 planes[2];
    for (int i = 0; i < 2; ++i) {
        const glm::dvec3 n = sa * t + sb * u + (i == 0 ? 1.0 : -1.0) * sc * v;
        const glm::dvec3 o = fr.ray(0.0, 0.0), dx = fr.ray(1.0, 0.0) - o, dy = fr.ray(0.0, 1.0) - o;
        planes[i] = glm::dvec3(glm::dot(n, dx), glm::dot(n, dy), glm::dot(n, o));
    }
    for (uint32_t y = 0; y < fr.h; ++y)
        for (uint32_t x = 0; x < fr.w; ++x) {
            const double X = x, Y = y;
            // Skip pixels wholly outside either half-plane (all four corners on the wrong side).
            bool out = false;
            for (const auto& p : planes) {
                double m = -1e300;
                for (double cx : {X, X + 1.0})
                    for (double cy : {Y, Y + 1.0}) m = std::max(m, p.x * cx + p.y * cy + p.z);
                out = out || m <= 0.0;
            }
            if (out) continue;
            std::vector<glm::dvec2> poly = {{X, Y}, {X + 1.0, Y}, {X + 1.0, Y + 1.0}, {X, Y + 1.0}};
            for (const auto& p : planes) poly = clip(poly, p);
            cov[size_t(y) * fr.w + x] += area(poly);
        }
}

struct StrandEnds {
    glm::dvec3 a;
    double ra;
    glm::dvec3 b;
    double rb;
};

struct Fan {
    GeoBuilder geo;
    double exact = 0.0;  // summed silhouette area, pixels
    std::vector<StrandEnds> ends;
    std::vector<double> coverage(const Frame& fr) const {  // exact per-pixel coverage
        std::vector<double> cov(size_t(fr.w) * fr.h, 0.0);
        for (const auto& e : ends) add_silhouette_coverage(fr, e.a, e.ra, e.b, e.rb, cov);
        return cov;
    }
};

// `count` strands (odd) from an apex 200 px left of the image, spread over -24..24 degrees in the image,
// each `segments` collinear segments long; width_px is the apex-end diameter in pixels at the apex's view
// depth. Neighbours are at least 200 px * tan(48 / (count - 1) degrees) apart.
Fan make_fan(const Frame& fr, const FanCase& fc, float width_px, int count = 17, int segments = 1) {
    Fan fan;
    fan.geo.material(glm::vec3(1.0f));
    const double f_px = 0.5 * double(fr.h) / fr.tan_half;
    const double z0 = fc.distance, z1 = fc.distance * fc.far_ratio;
    const glm::dvec2 apex(-200.0, 0.5 * fr.h + 0.37);  // off the pixel grid on purpose
    const double reach = 3.0 * fr.w;                   // far ends well outside the image
    const double wa = width_px * z0 / f_px, wb = wa * fc.taper;
    for (int i = 0; i < count; ++i) {
        const double th = glm::radians(-24.0 + 48.0 * i / (count - 1) + 0.41);
        const glm::dvec2 end = apex + reach * glm::dvec2(std::cos(th), std::sin(th));
        const glm::dvec3 a = fr.point(apex.x, apex.y, z0), b = fr.point(end.x, end.y, z1);
        std::vector<glm::vec3> pts;
        for (int k = 0; k <= segments; ++k) pts.push_back(glm::vec3(glm::mix(a, b, double(k) / segments)));
        fan.geo.strand(pts, float(wa), glm::vec3(0.5f), 0.0f, 0);
        // Diameters linear along the strand (the builder sets one for all its points).
        auto& th_pts = fan.geo.g.strands.thickness;
        for (int k = 0; k <= segments; ++k) th_pts[th_pts.size() - 1 - segments + k] = float(glm::mix(wa, wb, double(k) / segments));
        // The exact area of what the renderer was given (the float end points and diameters).
        fan.exact += silhouette_area(fr, glm::dvec3(pts.front()), 0.5 * double(float(wa)), glm::dvec3(pts.back()),
                                     0.5 * double(float(wb)));
        fan.ends.push_back({glm::dvec3(pts.front()), 0.5 * double(float(wa)), glm::dvec3(pts.back()), 0.5 * double(float(wb))});
    }
    return fan;
}

CameraDesc fan_camera(const FanCase& fc) {
    CameraDesc c;
    c.eye = fc.eye;
    c.target = fc.eye + glm::vec3(0.0f, 0.0f, -1.0f);
    c.up = glm::vec3(0.0f, 1.0f, 0.0f);
    c.fov_y_deg = fc.fov_deg;
    c.width = 400;
    c.height = 300;
    return c;
}

double total_alpha(const FrameImage& img) {
    double s = 0.0;
    for (auto& p : img.rgba) s += p.a;
    return s;
}

const FanCase kFans[] = {
    {"flat_d10", 30.0f, 10.0f, 1.0f, 1.0f, {0.0f, 0.0f, 0.0f}},
    {"flat_d300_offset_eye", 30.0f, 300.0f, 1.0f, 1.0f, {37.3f, 12.9f, -81.7f}},
    {"foreshortened", 30.0f, 4.0f, 6.0f, 1.0f, {1.3f, 1.6f, 2.9f}},
    {"tapered", 30.0f, 10.0f, 1.6f, 0.1f, {0.4f, 1.2f, 3.1f}},
    {"wide_fov90", 90.0f, 10.0f, 1.0f, 1.0f, {0.0f, 1.0f, 4.0f}},
};
const float kWidths[] = {0.02f, 0.25f, 0.5f, 1.0f, 4.0f};

class StrandSilhouette : public GpuTest, public ::testing::WithParamInterface<FanCase> {};

// The blending method's footprint: exact coverage of the exact silhouette, so within 1% per class (the
// footprint is exact to first order in the strand's angular width, 1e-3 here).
TEST_P(StrandSilhouette, BlendMatchesExactArea) {
    const FanCase fc = GetParam();
    const CameraDesc cam = fan_camera(fc);
    const Frame fr = frame_of(cam);
    for (float w : kWidths) {
        Fan fan = make_fan(fr, fc, w);
        FrameImage img = render(matte_scene(cam), fan.geo.g, test::fast_settings());
        ASSERT_FALSE(img.rgba.empty());
        const double got = total_alpha(img);
        std::printf("  %s blend w=%.2f px: alpha %.4f, exact %.4f, ratio %.4f\n", fc.name, w, got, fan.exact,
                    got / fan.exact);
        EXPECT_NEAR(got / fan.exact, 1.0, 0.01) << fc.name << " width " << w << " px";
    }
}

// The reference at 64 spp: within 1% per class. A class's total alpha is (hits / 64): with the jittered
// grid its standard error is at most that of a Poisson count, 1 / sqrt(hits). Thin classes therefore get
// more strands (and 32 segments each, so that the BVH stays tight): >= 1e5 hits per class, a standard
// error <= 0.33%, 1% is 3 of them. The bias this test exists for (a rounding in the cylinder test) made
// 0.25 px strands 1.42x too wide.
TEST_P(StrandSilhouette, ReferenceMatchesExactArea) {
    const FanCase fc = GetParam();
    const CameraDesc cam = fan_camera(fc);
    const Frame fr = frame_of(cam);
    RenderSettings rs = test::fast_settings();
    rs.method = Method::raytrace;
    rs.raytrace_spp = 64;
    for (float w : kWidths) {
        const int count = w <= 0.02f ? 257 : w <= 0.25f ? 129 : w <= 0.5f ? 65 : w <= 1.0f ? 33 : 17;
        Fan fan = make_fan(fr, fc, w, count, 32);
        FrameImage img = render(matte_scene(cam), fan.geo.g, rs);
        ASSERT_FALSE(img.rgba.empty());
        const double got = total_alpha(img);
        std::printf("  %s raytrace w=%.2f px: alpha %.4f, exact %.4f, ratio %.4f (1/sqrt(hits) %.4f)\n", fc.name, w,
                    got, fan.exact, got / fan.exact, 1.0 / std::sqrt(64.0 * fan.exact));
        EXPECT_NEAR(got / fan.exact, 1.0, 0.01) << fc.name << " width " << w << " px";
    }
}

// Per pixel, at a realistic distance (300 units, the eye off the origin), 1 px strands and 0.25 px ones:
// the blending method's alpha is the exact coverage of every pixel (1e-3: half-float coverage and the
// quad's float corners); the reference's per-pixel RMS error against the exact coverage falls as its
// samples grow (at least 1.6x per 4x samples: jittered sampling converges at least as fast as 2x), and
// its mean stays unbiased (within 3 standard errors).
class SilhouetteConvergence : public GpuTest {};

TEST_F(SilhouetteConvergence, PerPixel) {
    const FanCase fc = kFans[1];
    const CameraDesc cam = fan_camera(fc);
    const Frame fr = frame_of(cam);
    for (float w : {1.0f, 0.25f}) {
        // One segment per strand for the blend (joint edges crossing a pixel composite two fragments,
        // 1 - (1 - A1)(1 - A2), StrandCoverage), 32 for the reference (its BVH); the same silhouettes.
        Fan fan = make_fan(fr, fc, w, 17, 32);
        const std::vector<double> exact = fan.coverage(fr);
        RenderSettings rs = test::fast_settings();
        FrameImage blend = render(matte_scene(cam), make_fan(fr, fc, w, 17, 1).geo.g, rs);
        ASSERT_EQ(blend.rgba.size(), exact.size());
        double worst = 0.0;
        for (size_t i = 0; i < exact.size(); ++i) worst = std::max(worst, std::abs(double(blend.rgba[i].a) - exact[i]));
        std::printf("  w=%.2f blend: worst per-pixel |alpha - exact| %.2e\n", w, worst);
        EXPECT_LT(worst, 1e-3) << "width " << w;
        double prev = 0.0;
        for (uint32_t spp : {4u, 16u, 64u}) {
            rs.method = Method::raytrace;
            rs.raytrace_spp = spp;
            FrameImage ref = render(matte_scene(cam), fan.geo.g, rs);
            ASSERT_EQ(ref.rgba.size(), exact.size());
            double se = 0.0, sum = 0.0, covered = 0.0;
            for (size_t i = 0; i < exact.size(); ++i) {
                const double d = double(ref.rgba[i].a) - exact[i];
                if (exact[i] > 0.0 || ref.rgba[i].a > 0.0) se += d * d, covered += 1.0;
                sum += d;
            }
            const double rms = std::sqrt(se / covered);
            const double sigma = std::sqrt(fan.exact * spp) / spp;  // Poisson bound on the total's error
            std::printf("  w=%.2f raytrace %u spp: per-pixel rms %.4f, total error %.2f (sigma %.2f)\n", w, spp, rms,
                        sum, sigma);
            EXPECT_LT(std::abs(sum), 3.0 * sigma) << "width " << w << ", " << spp << " spp";
            if (prev > 0.0) {
                EXPECT_GT(prev / rms, 1.6) << "width " << w << ", " << spp << " spp";
            }
            prev = rms;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Fans, StrandSilhouette, ::testing::ValuesIn(kFans),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ff
