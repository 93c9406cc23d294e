// Deep opacity maps (--hair-shadows dom): fractional hair shadows, checked against their geometry.
//
// The scenes look straight down at a ground plane (ground_camera, one world unit per pixel) lit by a
// directional light at 45 degrees, so a strand's shadow lands beside its own image. With ambient 0 the
// direct term of a ground pixel is albedo * L * cos(45) times the lit fraction S, so the hairless
// render gives the lit value of every pixel and S = value / lit.
#include <cmath>
#include <random>

#include "builders.h"
#include "render/frame_constants.h"

namespace ff {
namespace {

using namespace test;

const glm::vec3 light_dir = glm::normalize(glm::vec3(0.0f, -1.0f, 1.0f));

struct DomScene {
    Scene scene;
    GeoBuilder b;
    uint32_t mat = 0;
    // unit: world units per pixel; ground: the ground plane's size (default: the view and a margin).
    DomScene(uint32_t w, uint32_t h, float unit = 1.0f, float ground = 0.0f)
        : scene(matte_scene(ground_camera(w, h, float(w) * unit))) {
        LightDesc l;
        l.direction = light_dir;
        scene.lights = {l};
        Mesh plane = ground > 0.0f ? make_plane({ground, ground}) : make_plane({float(w) + 40.0f, float(h) + 40.0f});
        plane.color = glm::vec3(1.0f);
        b.mesh(plane);
        mat = b.material(glm::vec3(0.0f));
    }
    // A hair material without ambient or specular light: a strand's pixels are its direct diffuse term, S times
    // the hairless render's.
    uint32_t diffuse_material() {
        HairMaterial m;
        m.ambient = glm::vec3(0.0f);
        m.specular = glm::vec3(0.0f);
        b.g.materials.push_back(m);
        return uint32_t(b.g.materials.size() - 1);
    }
    // World size of a texel of the hairless (and binary composite) map.
    float texel(uint32_t res) const { return make_light(scene.lights[0], b.g.bounds, res, 0).depth.z; }
    // World size of a texel of the deep opacity maps, whose window zooms onto the strands' bounds.
    float hair_texel(const RenderSettings& s) const {
        Bounds hair;
        for (const glm::vec3& p : b.g.strands.points) hair.grow(p);
        const gpu::GpuLight L = make_frame(scene, b.g.bounds, hair, s, 0).lights[0];
        return L.depth.z * L.hair_map.w;
    }
};

RenderSettings dom_settings(uint32_t res) {
    RenderSettings r = fast_settings();
    r.shadow_res = res;
    r.hair_shadow_mode = HairShadowMode::dom;
    r.dom_spacing = 1.0f;  // layers of one world unit: the ground is many layers behind the hair
    // Opacity maps as fine as the hairless map (before their zoom onto the hair): the filtered
    // shadows span several pixels, so pixel sums measure them.
    r.dom_res = res;
    return r;
}

// Sets every strand's diameter to w deep-opacity texels (the maps' bounds do not depend on it); returns it.
float set_width_texels(DomScene& d, float w, uint32_t res) {
    const float thickness = w * d.hair_texel(dom_settings(res));
    for (auto& t : d.b.g.strands.thickness) t = thickness;
    return thickness;
}

// The scene rendered without hair shadows (every ground pixel's lit value) and with deep opacity maps.
struct LitAndDom {
    FrameImage lit, dom;
};
LitAndDom render_lit_and_dom(const DomScene& d, uint32_t res) {
    RenderSettings none = dom_settings(res);
    none.hair_shadows = false;
    return {render(d.scene, d.b.g, none), render(d.scene, d.b.g, dom_settings(res))};
}

// Total darkening of the ground, in pixels: sum over pixels of 1 - S, away from the strands' own
// image (rows [skip0, skip1)).
double darkening(const FrameImage& lit, const FrameImage& img, int skip0, int skip1) {
    double sum = 0.0;
    for (uint32_t y = 0; y < img.height; ++y) {
        if (int(y) >= skip0 && int(y) < skip1) continue;
        for (uint32_t x = 0; x < img.width; ++x) {
            float l = lit.rgba[y * img.width + x].g, v = img.rgba[y * img.width + x].g;
            if (l > 1e-4f) sum += 1.0 - v / l;
        }
    }
    return sum;
}

// A straight strand w deep-opacity texels wide casts a shadow of its own area (width / cos(45) x
// the image width), within 5%, for w from 0.1 to 2; the binary composite buffer makes a thin strand
// cast at least a whole texel of its own map.
class DomThinShadow : public GpuTest, public ::testing::WithParamInterface<float> {};

TEST_P(DomThinShadow, DarkeningIntegratesToShadowArea) {
    const float w_texels = GetParam();
    // Eight pixels per world unit and coarse maps on a large ground (binary texels of about 0.65
    // units on the ground, deep-opacity ones of about 0.2): the filtered shadow must span many
    // pixels for the pixel sum to measure its area.
    const uint32_t W = 128, H = 96, res = 128;
    const float unit = 0.125f;
    DomScene d(W, H, unit, 40.0f);
    const float zs = -3.0f, h = 4.0f, half = 0.5f * float(W) * unit + 2.0f;
    d.b.strand(line({-half, h, zs}, {half, h, zs}, 16), 0.01f, glm::vec3(0.5f), 0.0f, d.mat);
    const float thickness = set_width_texels(d, w_texels, res);
    const auto [lit, dom] = render_lit_and_dom(d, res);
    RenderSettings bin = dom_settings(res);
    bin.hair_shadow_mode = HairShadowMode::binary;
    FrameImage binary = render(d.scene, d.b.g, bin);
    ASSERT_FALSE(dom.rgba.empty());

    // The strand's own image is at row (zs + H unit / 2) / unit; its shadow at z = zs + h.
    const int own = int((zs + 0.5f * float(H) * unit) / unit);
    const double px_area = double(unit) * unit;
    const double expected = double(thickness) * std::sqrt(2.0) * double(W) * unit;
    const double got = darkening(lit, dom, own - 8, own + 9) * px_area;
    EXPECT_NEAR(got / expected, 1.0, 0.05) << "w = " << w_texels << " texels: darkening " << got << ", area " << expected;
    if (w_texels < 0.5f) {
        const double bin_got = darkening(lit, binary, own - 8, own + 9) * px_area;
        const double texel_row = double(d.texel(res)) * std::sqrt(2.0) * double(W) * unit;
        EXPECT_GT(bin_got, 0.8 * texel_row) << "the binary buffer should cast about a texel row";
    }
    if (HasFailure()) std::printf("images in %s\n", dump_images("DomThinShadow", dom, &lit).c_str());
}

INSTANTIATE_TEST_SUITE_P(Widths, DomThinShadow, ::testing::Values(0.1f, 0.3f, 1.0f, 2.0f));

// The same for a strand oblique in the light's map (35 degrees to its axes: the strand runs along x + z,
// its shadow along the image's diagonal), within 2%: a walk that spread a wide strand over texels one
// texel apart across its centre line cast 0.92 / 0.65 / 0.97 / 0.74 of the area at 1 / 1.5 / 2.5 / 3.5
// texels (offsets rounding to one texel, one texel's coverage split between steps and combined as
// independent occluders); the straight strand above never showed it.
class DomObliqueShadow : public GpuTest, public ::testing::WithParamInterface<float> {};

TEST_P(DomObliqueShadow, DarkeningIntegratesToShadowArea) {
    const float w_texels = GetParam();
    const uint32_t W = 128, H = 96, res = 128;
    const float unit = 0.125f;
    DomScene d(W, H, unit, 40.0f);
    const float h = 4.0f;
    // Points (t, h, t - h): the light (along (0, -1, 1)) casts them to (t, 0, t) on the ground.
    d.b.strand(line({-10.0f, h, -10.0f - h}, {10.0f, h, 10.0f - h}, 32), 0.01f, glm::vec3(0.5f), 0.0f, d.mat);
    const float thickness = set_width_texels(d, w_texels, res);
    const auto [lit, dom] = render_lit_and_dom(d, res);
    ASSERT_FALSE(dom.rgba.empty());

    // Per column, the darkening of the rows within 12 of the shadow's centre line (the strand's own image
    // is 32 rows away). The shadow is a band of width thickness x sqrt(3/4) x sqrt(2) across the diagonal,
    // sqrt(3) x thickness high in a column.
    double got = 0.0;
    int columns = 0;
    for (int x = 24; x < 104; ++x) {
        const float wx = (float(x) + 0.5f) * unit - 0.5f * float(W) * unit;
        const int row = int((wx + 0.5f * float(H) * unit) / unit);
        if (row - 12 < 0 || row + 12 >= int(H)) continue;
        columns++;
        for (int y = row - 12; y <= row + 12; ++y) {
            const float l = lit.rgba[y * W + x].g, v = dom.rgba[y * W + x].g;
            if (l > 1e-4f) got += (1.0 - v / l) * double(unit) * unit;
        }
    }
    ASSERT_GT(columns, 60);
    const double expected = std::sqrt(3.0) * double(thickness) * columns * unit;
    EXPECT_NEAR(got / expected, 1.0, 0.02) << "w = " << w_texels << " texels: darkening " << got << ", area " << expected;
    if (HasFailure()) std::printf("images in %s\n", dump_images("DomObliqueShadow", dom, &lit).c_str());
}

INSTANTIATE_TEST_SUITE_P(Widths, DomObliqueShadow, ::testing::Values(0.3f, 1.0f, 1.5f, 2.5f, 3.5f));

// The same under a spot light straight above, the strand 37 degrees off its axis (measured across the
// strand): the light's view is a perspective one, where a round strand's silhouette is wider than its
// diameter's image by sqrt(1 + slope^2) (1.25 here). The shadow on the ground is the strip between the
// ground lines of the two planes through the light that touch the strand, computed exactly below; the
// darkening must integrate to its area (5%, as above): measured 0.970 of it; depositing the diameter's
// width instead gave 0.776.
class DomSpotShadow : public GpuTest, public ::testing::WithParamInterface<float> {};

TEST_P(DomSpotShadow, DarkeningIntegratesToSilhouetteShadow) {
    const float thickness = GetParam();
    const uint32_t W = 128, H = 96;
    const float unit = 0.125f;
    DomScene d(W, H, unit, 60.0f);
    const glm::vec3 light_pos(0.0f, 6.0f, 0.0f);
    LightDesc spot;
    spot.type = LightType::spot;
    spot.position = light_pos;
    spot.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    spot.cone_deg = 70.0f;
    d.scene.lights = {spot};
    const float zs = -3.0f, h = 2.0f, half = 14.0f;  // its shadow spans the view's width (x 1.5)
    d.b.strand(line({-half, h, zs}, {half, h, zs}, 32), thickness, glm::vec3(0.5f), 0.0f, d.mat);

    const auto [lit, dom] = render_lit_and_dom(d, 256);
    ASSERT_FALSE(dom.rgba.empty());

    // Exact shadow: in the plane across the strand (y, z), the tangent lines from the light to the circle
    // of radius r around (h, zs), met with the ground y = 0.
    const double r = 0.5 * thickness;
    const glm::dvec2 L(light_pos.y, light_pos.z), C(h, zs);
    const glm::dvec2 to = C - L;
    const double D = glm::length(to), al = std::asin(r / D), ph = std::atan2(to.y, to.x);
    double zg[2];
    for (int i = 0; i < 2; ++i) {
        const double a = ph + (i == 0 ? al : -al);
        const glm::dvec2 u(std::cos(a), std::sin(a));
        zg[i] = L.y + (-L.x / u.x) * u.y;
    }
    const double expected = std::abs(zg[0] - zg[1]) * double(W) * unit;
    const int own = int((zs + 0.5f * float(H) * unit) / unit);
    const double got = darkening(lit, dom, own - 4, own + 5) * double(unit) * unit;
    std::printf("  spot thickness %.3f: darkening / exact %.4f\n", thickness, got / expected);
    EXPECT_NEAR(got / expected, 1.0, 0.05) << "thickness " << thickness << ": darkening " << got << ", shadow area "
                                           << expected;
    if (HasFailure()) std::printf("images in %s\n", dump_images("DomSpotShadow", dom, &lit).c_str());
}

INSTANTIATE_TEST_SUITE_P(Thickness, DomSpotShadow, ::testing::Values(0.01f, 0.03f));

// Level of detail thins the light views of the deep opacity maps (stochastically, widening the
// strands kept) in their walk: the mean transmittance behind a band of random strands 0.1 texels
// wide (f = 0.4 of them kept at --lod-px 0.25, each 2.5 times as wide) stays within 0.05 of the
// unthinned maps'. Kept strands that were not widened would transmit about 0.2 more. The strands
// (4800, each 2 units long) are outside the camera's view, which sees only the ground.
class DomThinning : public GpuTest {};

TEST_F(DomThinning, KeepsMeanTransmittance) {
    const uint32_t W = 128, H = 96, res = 256;
    const float unit = 0.125f;  // the view: 16 x 12 world units
    DomScene d(W, H, unit, 60.0f);
    const float h = 10.0f, zs = -10.0f;  // shadows shift 10 units toward +z: the band lands on z in [-4, 4]
    // Short strands at random places, so that the kept ones are spread over every texel.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> along(-11.0f, 11.0f), offset(-4.0f, 4.0f);
    for (int i = 0; i < 4800; ++i) {
        const float x = along(rng), z = zs + offset(rng);
        d.b.strand(line({x - 1.0f, h, z}, {x + 1.0f, h, z}, 2), 0.01f, glm::vec3(0.5f), 0.0f, d.mat);
    }
    RenderSettings full = dom_settings(res);
    full.dom_spacing = 0.0f;  // default layers
    const float thickness = 0.1f * d.hair_texel(full);
    for (auto& t : d.b.g.strands.thickness) t = thickness;
    RenderSettings thinned = full;
    thinned.lod = true;
    thinned.lod_px = 0.25f;
    RenderSettings none = full;
    none.hair_shadows = false;
    FrameImage lit = render(d.scene, d.b.g, none);
    FrameImage a = render(d.scene, d.b.g, full);
    FrameImage b = render(d.scene, d.b.g, thinned);
    ASSERT_FALSE(a.rgba.empty() || b.rgba.empty());
    // Ground rows with z in [-3, 3], away from the band's edges; columns away from the view's edges.
    auto mean_s = [&](const FrameImage& img) {
        double sum = 0.0;
        int count = 0;
        for (int y = int(H) / 2 - 24; y < int(H) / 2 + 24; ++y)
            for (int x = 16; x < int(W) - 16; ++x) {
                sum += img.rgba[y * W + x].g / lit.rgba[y * W + x].g;
                ++count;
            }
        return sum / count;
    };
    const double s_full = mean_s(a), s_thin = mean_s(b);
    EXPECT_GT(s_full, 0.3);
    EXPECT_LT(s_full, 0.85);
    EXPECT_NEAR(s_thin, s_full, 0.05) << "thinned light views: mean transmittance " << s_thin << ", full " << s_full;
    if (HasFailure()) std::printf("images in %s\n", dump_images("DomThinning", b, &a).c_str());
}

// N sheets of opacity a between the light and the ground: the ground behind all of them receives
// (1 - a)^N of the light (within 3%, the coverage quantization at the sheets' edges being away
// from the measured line); a ground point behind fewer sheets receives more; S stays in [0, 1].
class DomLayers : public GpuTest {};

TEST_F(DomLayers, TransmittanceIsProductAndMonotonic) {
    const uint32_t W = 96, H = 96, res = 512;
    const float a = 0.4f;
    const float zs = -25.0f, h = 30.0f;
    double previous = 1.0;
    for (int n = 1; n <= 4; ++n) {
        DomScene d(W, H);
        // Strands stacked toward the light, each 4 texels wide (fully covering the texels under
        // its centre line) and at least 4 world units (its shadow spans several rows), 3 world
        // units apart along the light.
        d.b.strand(line({-70, h, zs}, {70, h, zs}, 14), 0.01f, glm::vec3(0.5f), 1.0f - a, d.mat);
        const float thickness = std::max(4.0f * d.hair_texel(dom_settings(res)), 4.0f);
        d.b.g = {};
        d.b.mesh([&] {
            Mesh p = make_plane({float(W) + 40.0f, float(H) + 40.0f});
            p.color = glm::vec3(1.0f);
            return p;
        }());
        d.mat = d.b.material(glm::vec3(0.0f));
        for (int j = 0; j < n; ++j) {
            glm::vec3 off = -light_dir * (3.0f * float(j));
            d.b.strand(line(glm::vec3(-70, h, zs) + off, glm::vec3(70, h, zs) + off, 14), thickness, glm::vec3(0.5f),
                       1.0f - a, d.mat);
        }
        RenderSettings none = dom_settings(res);
        none.hair_shadows = false;
        RenderSettings rs = dom_settings(res);
        rs.pcf = 1;
        FrameImage lit = render(d.scene, d.b.g, none);
        FrameImage img = render(d.scene, d.b.g, rs);
        ASSERT_FALSE(img.rgba.empty());
        // Shadow centre on the ground: z = zs + h (all sheets line up along the light).
        const int row = int(zs + h + float(H) / 2.0f);
        double sum = 0.0;
        int count = 0;
        for (int x = 20; x < int(W) - 20; ++x) {
            float l = lit.rgba[row * W + x].g, v = img.rgba[row * W + x].g;
            float s = v / l;
            EXPECT_GE(s, -1e-4f);
            EXPECT_LE(s, 1.0f + 1e-4f);
            sum += s;
            ++count;
        }
        const double mean = sum / count, expected = std::pow(1.0 - a, n);
        EXPECT_NEAR(mean, expected, 0.03) << n << " sheets of opacity " << a;
        EXPECT_LT(mean, previous) << "more sheets in front must transmit less";
        previous = mean;
        if (HasFailure()) {
            std::printf("images in %s\n", dump_images("DomLayers", img, &lit).c_str());
            return;
        }
    }
}

// A strand behind hair is shadowed by that hair, not by itself: an opaque strand 16 world units behind a sheet of
// opacity 0.5 along the light receives half the light, whether it is 0.6 deep-opacity texels wide (the thin walk)
// or 6 (the swept band). Its own deposit lies in the maps at its own depth, in a deeper layer than the sheet's;
// read back in, it left 0.35 of the light at 0.6 texels and 0.005 at 6. The sheet itself is unshadowed.
class DomOwnStrand : public GpuTest, public ::testing::WithParamInterface<uint32_t> {};

TEST_P(DomOwnStrand, LeftOutOfItsLitFraction) {
    const uint32_t W = 96, H = 64, res = GetParam();
    DomScene d(W, H);
    const uint32_t m = d.diffuse_material();
    const float zs = -20.0f, h = 20.0f;
    // The back strand is moved 0.4 across the light from straight behind the sheet's axis, so that neither lies on
    // the boundary of a row of texels (the maps' window centres the hair), where the walk's choice of row is not
    // the lookup's to the bit.
    const glm::vec3 a(-60, h, zs), b(60, h, zs);
    const glm::vec3 behind = light_dir * 16.0f + glm::normalize(glm::vec3(0, 1, 1)) * 0.4f;
    d.b.strand(line(a, b, 12), 12.0f, glm::vec3(0.8f), 0.5f, m);                    // the sheet, 12 wide
    d.b.strand(line(a + behind, b + behind, 12), 1.5f, glm::vec3(0.8f), 0.0f, m);  // opaque, 1.5 wide
    const float w_texels = 1.5f / d.hair_texel(dom_settings(res));
    RenderSettings none = dom_settings(res);
    none.hair_shadows = false;
    FrameImage ref = render(d.scene, d.b.g, none);
    FrameImage img = render(d.scene, d.b.g, dom_settings(res));
    ASSERT_FALSE(img.rgba.empty());
    // Image rows (one world unit per pixel, z down the image): the sheet's centre and a row the back strand
    // covers whole (its band spans rows 22.8-24.3).
    const int sheet_row = int(zs + float(H) / 2.0f), back_row = int(zs + behind.z + float(H) / 2.0f);
    double sheet = 0.0, back = 0.0;
    int n = 0;
    for (int x = 20; x < int(W) - 20; ++x, ++n) {
        sheet += img.rgba[sheet_row * W + x].g / ref.rgba[sheet_row * W + x].g;
        back += img.rgba[back_row * W + x].g / ref.rgba[back_row * W + x].g;
    }
    EXPECT_NEAR(sheet / n, 1.0, 1e-3) << "the front sheet is unshadowed";
    EXPECT_NEAR(back / n, 0.5, 0.02) << "a strand " << w_texels << " texels wide behind a sheet of opacity 0.5";
    if (HasFailure()) std::printf("images in %s\n", dump_images("DomOwnStrand", img, &ref).c_str());
}

INSTANTIATE_TEST_SUITE_P(Widths, DomOwnStrand, ::testing::Values(48u, 512u));

// The front strand of a stack is unshadowed by hair: its pixels equal those rendered without hair
// shadows. And an opaque mesh between the light and everything lets no light through, whatever the
// hair does.
class DomFrontAndOccluder : public GpuTest {};

TEST_F(DomFrontAndOccluder, FrontStrandLitAndNoLeakThroughMesh) {
    const uint32_t W = 96, H = 64, res = 512;
    DomScene d(W, H);
    const uint32_t m = d.diffuse_material();
    const float zs = -10.0f, h = 20.0f;
    // Front strand nearest the light, two behind it along the light direction.
    for (int j = 0; j < 3; ++j) {
        glm::vec3 off = light_dir * (8.0f * float(j));  // 5.7 pixels apart in the image
        d.b.strand(line(glm::vec3(-60, h, zs) + off, glm::vec3(60, h, zs) + off, 12), 1.5f, glm::vec3(0.8f), 0.5f, m);
    }
    RenderSettings none = dom_settings(res);
    none.hair_shadows = false;
    FrameImage ref = render(d.scene, d.b.g, none);
    FrameImage img = render(d.scene, d.b.g, dom_settings(res));
    ASSERT_FALSE(img.rgba.empty());
    // The front strand's image row (it is the topmost: largest y, seen first from above).
    const int row = int(zs + float(H) / 2.0f);
    for (int x = 20; x < int(W) - 20; ++x) {
        const glm::vec4 a = ref.rgba[row * W + x], b = img.rgba[row * W + x];
        ASSERT_NEAR(a.g, b.g, 1e-3f) << "front strand pixel " << x << " darkened by hair shadows";
    }

    // An opaque quad high above blocks the light for the whole view: ground and hair get no direct light.
    Mesh roof;
    roof.positions = {{-200, 60, -200}, {200, 60, -200}, {200, 60, 200}, {-200, 60, 200}};
    roof.normals.assign(4, glm::vec3(0, 1, 0));
    roof.indices = {0, 1, 2, 0, 2, 3};
    roof.color = glm::vec3(1.0f);
    d.b.mesh(roof);
    Scene below = d.scene;
    below.camera.eye = glm::vec3(0.0f, 50.0f, 0.0f);  // under the roof, looking down
    FrameImage dark = render(below, d.b.g, dom_settings(res));
    ASSERT_FALSE(dark.rgba.empty());
    float brightest = 0.0f;
    for (auto& c : dark.rgba) brightest = std::max(brightest, c.g);
    EXPECT_LT(brightest, 1e-4f) << "light leaked through the opaque roof";
}

}  // namespace
}  // namespace ff
