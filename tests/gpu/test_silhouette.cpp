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
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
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

// gtest prints a parameter by its bytes unless told otherwise.
void PrintTo(const FanCase& c, std::ostream* os) { *os << c.name; }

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

// The two half-planes, in pixel coordinates (a.x + b.y + c >= 0), whose intersection is the image of the
// lateral surface of the cone frustum a (radius ra) -> b (radius rb): the planes through the eye that touch it.
std::array<glm::dvec3, 2> silhouette_planes(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb) {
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
    // n . ray(px, py) is affine in (px, py).
    const glm::dvec3 o = fr.ray(0.0, 0.0), dx = fr.ray(1.0, 0.0) - o, dy = fr.ray(0.0, 1.0) - o;
    std::array<glm::dvec3, 2> planes;
    for (int i = 0; i < 2; ++i) {
        const glm::dvec3 n = sa * t + sb * u + (i == 0 ? 1.0 : -1.0) * sc * v;
        planes[i] = glm::dvec3(glm::dot(n, dx), glm::dot(n, dy), glm::dot(n, o));
    }
    return planes;
}

// Exact image area of the lateral surface of the cone frustum a (radius ra) -> b (radius rb), clipped to
// the image; both ends must be outside the image.
double silhouette_area(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb) {
    std::vector<glm::dvec2> poly = {{0.0, 0.0}, {double(fr.w), 0.0}, {double(fr.w), double(fr.h)}, {0.0, double(fr.h)}};
    for (const glm::dvec3& p : silhouette_planes(fr, a, ra, b, rb)) poly = clip(poly, p);
    return area(poly);
}

// Exact per-pixel coverage of the same wedge (the strand's image), added into cov (w x h, row 0 at the top).
void add_silhouette_coverage(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb, std::vector<double>& cov) {
    const std::array<glm::dvec3, 2> planes = silhouette_planes(fr, a, ra, b, rb);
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

// Exact image area of a strand segment with round ends (a cone frustum and the balls at its two points)
// whose image lies inside the view: for a cylinder the solid is the convex hull of its two balls (for a
// cone within O(taper slope^2) of it), and a perspective projection keeps convex hulls, so its image is
// the convex hull of the two balls' images. A ball's image is the projection of the circle where the
// cone of rays from the eye touches it (each sampled at 4096 points: the polygon's area is within 1e-6
// of the curve's).
double capped_area(const Frame& fr, glm::dvec3 a, double ra, glm::dvec3 b, double rb) {
    std::vector<glm::dvec2> pts;
    const int n = 4096;
    for (int end = 0; end < 2; ++end) {
        const glm::dvec3 c = end == 0 ? a : b;
        const double r = end == 0 ? ra : rb;
        const glm::dvec3 v = fr.eye - c;
        const double d2 = glm::dot(v, v);
        const glm::dvec3 centre = c + v * (r * r / d2), axis = v / std::sqrt(d2);
        const double rho = r * std::sqrt(1.0 - r * r / d2);
        const glm::dvec3 e1 = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
        const glm::dvec3 e2 = glm::cross(axis, e1);
        for (int i = 0; i < n; ++i) {
            const double ph = 2.0 * M_PI * i / n;
            const glm::dvec3 p = centre + rho * (std::cos(ph) * e1 + std::sin(ph) * e2);
            const glm::dvec3 rel = p - fr.eye;
            const double z = glm::dot(rel, fr.f);
            const double sx = glm::dot(rel, fr.r) / (z * fr.tan_half * fr.aspect), sy = glm::dot(rel, fr.u) / (z * fr.tan_half);
            pts.push_back({(sx + 1.0) * 0.5 * fr.w, (1.0 - sy) * 0.5 * fr.h});
        }
    }
    // Monotone chain convex hull.
    std::sort(pts.begin(), pts.end(), [](auto p, auto q) { return p.x < q.x || (p.x == q.x && p.y < q.y); });
    auto cross = [](glm::dvec2 o, glm::dvec2 p, glm::dvec2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
    std::vector<glm::dvec2> hull(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
        hull[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, lo = k + 1; i-- > 0;) {
        while (k >= lo && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
        hull[k++] = pts[i];
    }
    hull.resize(k - 1);
    return area(hull);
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

// Short strands wholly inside the view, round at both ends (a single segment is root and tip), in
// random directions (some nearly along the view ray, some across it), off the view axis at 60 degrees
// field of view, cylinders and tapered ones (30% over 20 px): the image's total alpha is the sum of the
// solids' exact image areas (capped_area), within 1% for the blend and for the 64-spp reference.
// (The blend joins its per-end half widths with straight edges and puts half an ellipse on each end
// edge: exact in area for a cylinder to first order in its angular width; a cone's outline is the common
// tangent of its end balls' images, which touches them off the end edges: second order in the taper
// slope.)
class CappedSilhouette : public GpuTest {};

TEST_F(CappedSilhouette, BlendAndReferenceMatchHullArea) {
    CameraDesc cam;
    cam.eye = glm::vec3(0.7f, 1.4f, 3.2f);
    cam.target = cam.eye + glm::vec3(0.0f, 0.0f, -1.0f);
    cam.fov_y_deg = 60.0f;
    cam.width = 400;
    cam.height = 300;
    const Frame fr = frame_of(cam);
    const double f_px = 0.5 * fr.h / fr.tan_half;
    for (float w : {1.0f, 3.0f, 6.0f}) {
        GeoBuilder b;
        b.material(glm::vec3(1.0f));
        double exact = 0.0;
        uint32_t rng = 12345u + uint32_t(w * 10.0f);
        auto rnd = [&] { rng = rng * 1664525u + 1013904223u; return double(rng >> 8) / 16777216.0; };
        // One strand per 80 x 75 px cell, centred in it, 25 px long on screen at most: no overlaps.
        for (int cy = 0; cy < 4; ++cy)
            for (int cx = 0; cx < 5; ++cx) {
                const double z = 5.0 + 10.0 * rnd();
                const glm::dvec3 c = fr.point(80.0 * cx + 40.0 + 3.0 * rnd(), 75.0 * cy + 37.5 + 3.0 * rnd(), z);
                glm::dvec3 dir(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
                if ((cx + cy) % 4 == 0) dir = glm::normalize(c - fr.eye) + 0.3 * dir;  // nearly end-on
                dir = glm::normalize(dir);
                const double px = z / f_px;  // world size of a pixel at c
                const double half_len = 10.0 * px;
                const double wa = w * px, wb = (cx % 2 == 0) ? wa : 0.7 * wa;
                const glm::vec3 pts[2] = {glm::vec3(c - half_len * dir), glm::vec3(c + half_len * dir)};
                b.strand(pts, float(wa), glm::vec3(0.5f), 0.0f, 0);
                b.g.strands.thickness.back() = float(wb);
                exact += capped_area(fr, glm::dvec3(pts[0]), 0.5 * double(float(wa)), glm::dvec3(pts[1]), 0.5 * double(float(wb)));
            }
        FrameImage blend = render(matte_scene(cam), b.g, test::fast_settings());
        RenderSettings rs = test::fast_settings();
        rs.method = Method::raytrace;
        rs.raytrace_spp = 64;
        FrameImage ref = render(matte_scene(cam), b.g, rs);
        ASSERT_FALSE(blend.rgba.empty());
        ASSERT_FALSE(ref.rgba.empty());
        const double gb = total_alpha(blend), gr = total_alpha(ref);
        std::printf("  capped w=%.0f px: exact %.2f, blend %.4f, raytrace %.4f (1/sqrt(hits) %.4f)\n", w, exact, gb / exact,
                    gr / exact, 1.0 / std::sqrt(64.0 * exact));
        EXPECT_NEAR(gb / exact, 1.0, 0.01) << "blend, width " << w << " px";
        EXPECT_NEAR(gr / exact, 1.0, 0.01) << "reference, width " << w << " px";
    }
}

// The reference's joints are round: a zigzag strand (90-degree bends, 10 px wide, seen square-on through
// a nearly orthographic camera) covers its segments' rectangles plus, at each bend, the joint ball's
// quarter disc outside them: per bend  2 L w - w^2 / 4 + pi w^2 / 16  for the two half-segments meeting
// there. Open-ended segments leave the outer corner of every bend uncovered (measured: 0.912 of this
// area). 0.8% (the noise is 0.24%).
class ReferenceJoints : public GpuTest {};

TEST_F(ReferenceJoints, RoundBends) {
    const uint32_t W = 200, H = 150;
    const float w = 10.0f, L = 12.0f;
    GeoBuilder b;
    b.material(glm::vec3(1.0f));
    // A staircase: up, right, up, right, ... 12 bends 12 px apart (more than w: their corners do not
    // interact), ends far outside the image (left and right).
    std::vector<glm::vec3> pts = {{-300.0f, -40.0f, 0.0f}, {-60.0f, -40.0f, 0.0f}};
    glm::vec3 p = pts.back();
    for (int i = 0; i < 11; ++i) {
        p += (i % 2 == 0) ? glm::vec3(0.0f, L, 0.0f) : glm::vec3(L, 0.0f, 0.0f);
        pts.push_back(p);
    }
    pts.push_back(p + glm::vec3(300.0f, 0.0f, 0.0f));
    b.strand(pts, w, glm::vec3(0.5f), 0.0f, 0);
    // Exact: the tube's length inside the image times w, minus w^2/4 and plus pi w^2/16 per bend (every
    // bend is at least w from the image's edges). The axis inside the image: x from -100 to 100.
    double length = 0.0;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
        glm::vec3 a = pts[i], c = pts[i + 1];
        a.x = std::clamp(a.x, -100.0f, 100.0f);
        c.x = std::clamp(c.x, -100.0f, 100.0f);
        length += glm::length(c - a);
    }
    const int bends = int(pts.size()) - 2;
    const double exact = length * w + bends * (-0.25 * w * w + M_PI * w * w / 16.0);
    RenderSettings rs = test::fast_settings();
    rs.method = Method::raytrace;
    rs.raytrace_spp = 64;
    FrameImage ref = render(matte_scene(test::square_camera(W, H, float(W))), b.g, rs);
    ASSERT_FALSE(ref.rgba.empty());
    const double got = total_alpha(ref);
    std::printf("  zigzag: alpha %.2f, exact (round joints) %.2f, ratio %.4f\n", got, exact, got / exact);
    EXPECT_NEAR(got / exact, 1.0, 0.008);
}

INSTANTIATE_TEST_SUITE_P(Fans, StrandSilhouette, ::testing::ValuesIn(kFans),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ff
