// Level of detail (RenderSettings::lod): what it must preserve, and what it must never remove.
#include <algorithm>
#include <cmath>
#include <random>

#include "builders.h"

namespace ff {
namespace {

using namespace test;

// A wide patch of sparse random sub-pixel strands (0.2 px, lod_px 0.5: each kept with probability
// 0.4 and drawn 2.5x wider) keeps its mean coverage and its mean colour. The selection is random, so
// the tolerance follows from the statistics: about 1,000 strands kept of 2,560 give a relative
// standard deviation of sqrt(0.6 / 1024) = 2.4% in total coverage; the bound is 8% (3.3 sigma).
// The colour of the covered pixels does not depend on which strands are kept: 2%.
class LodStochastic : public GpuTest {};

TEST_F(LodStochastic, CoverageAndColourPreserved) {
    const uint32_t W = 512, H = 512;
    Scene s = matte_scene(square_camera(W, H, float(W)));
    GeoBuilder b;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f), c(0.1f, 0.9f);
    // Colour comes from the material's Ka (no lights): one material per strand colour band.
    std::vector<uint32_t> mats;
    for (int i = 0; i < 8; ++i) mats.push_back(b.material(glm::vec3(c(rng), c(rng), c(rng))));
    for (int i = 0; i < 2560; ++i) {
        glm::vec3 a(-300.0f, u(rng) * float(H), 0.0f), e(300.0f, u(rng) * float(H), 0.0f);
        b.strand(line(a, e, 8), 0.2f, glm::vec3(0.5f), 0.0f, mats[size_t(i) % mats.size()]);
    }
    RenderSettings off = fast_settings();
    RenderSettings on = off;
    on.lod = true;
    on.lod_px = 0.5f;
    FrameStats st;
    FrameImage full = render(s, b.g, off);
    FrameImage lod = render(s, b.g, on, &st);
    ASSERT_FALSE(lod.rgba.empty());
    EXPECT_GT(st.lod_thinned, 1000u) << "the patch should have been thinned";
    EXPECT_LT(st.lod_strands, 1300u);
    auto means = [](const FrameImage& img) {
        double a = 0.0;
        glm::dvec3 col(0.0);
        for (auto& p : img.rgba) {
            a += p.a;
            col += glm::dvec3(p);
        }
        return std::make_pair(a / double(img.rgba.size()), col / std::max(a, 1e-9));  // straight colour
    };
    auto [a_full, c_full] = means(full);
    auto [a_lod, c_lod] = means(lod);
    EXPECT_NEAR(a_lod / a_full, 1.0, 0.08) << "mean alpha " << a_lod << " vs full detail " << a_full;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c_lod[i] / c_full[i], 1.0, 0.02) << "channel " << i;
}

// The strands kept farther away are a subset of those kept nearer (keys fixed per strand, the keep
// fraction falling with distance), so strands only leave as the camera recedes.
class LodSubset : public GpuTest {};

TEST_F(LodSubset, FartherKeepsSubsetOfNearer) {
    GeoBuilder b;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const uint32_t m = b.material(glm::vec3(0.6f));
    for (int i = 0; i < 3000; ++i) {
        glm::vec3 root(u(rng), u(rng), 0.0f);
        b.strand(line(root, root + glm::vec3(0.0f, 0.5f, 0.2f * u(rng)), 6), 0.002f, glm::vec3(0.5f), 0.0f, m);
    }
    RenderSettings on = fast_settings();
    on.lod = true;
    std::vector<std::vector<uint32_t>> kept;
    for (float dist : {3.0f, 6.0f, 12.0f, 24.0f}) {
        Scene s = matte_scene(square_camera(160, 120, 4.0f));
        s.camera.eye = glm::vec3(0.0f, 0.2f, dist);
        s.camera.target = glm::vec3(0.0f, 0.2f, 0.0f);
        s.camera.fov_y_deg = 40.0f;
        auto r = Renderer::create(context(), s, b.g, on);
        ASSERT_TRUE(r) << r.error().message;
        ASSERT_TRUE((*r)->render());
        kept.push_back((*r)->drawn_strands());
    }
    for (size_t i = 1; i < kept.size(); ++i) {
        EXPECT_LT(kept[i].size(), kept[i - 1].size()) << "farther views must keep fewer strands";
        EXPECT_TRUE(std::includes(kept[i - 1].begin(), kept[i - 1].end(), kept[i].begin(), kept[i].end()))
            << "strands kept at distance step " << i << " are not all kept at the nearer step";
    }
    EXPECT_GT(kept.back().size(), 0u);
}

// Culling never removes a visible strand: a thick strand (never thinned) mostly outside the view,
// crossing into it at the edge, renders exactly as at full detail; one wholly outside is culled.
class LodCulling : public GpuTest {};

TEST_F(LodCulling, StrandAtFrustumEdgeStays) {
    const uint32_t W = 96, H = 64;
    Scene s = matte_scene(square_camera(W, H, float(W)));
    GeoBuilder b;
    const uint32_t m = b.material(glm::vec3(1.0f));
    // From far left, outside, to 3 pixels inside the left edge; and one entirely outside (right).
    b.strand(line({-200.0f, 5.0f, 0.0f}, {-45.0f, 7.0f, 0.0f}, 20), 2.0f, glm::vec3(0.5f), 0.0f, m);
    b.strand(line({60.0f, 0.0f, 0.0f}, {120.0f, 4.0f, 0.0f}, 8), 2.0f, glm::vec3(0.5f), 0.0f, m);
    RenderSettings off = fast_settings();
    RenderSettings on = off;
    on.lod = true;
    FrameStats st;
    FrameImage full = render(s, b.g, off);
    FrameImage lod = render(s, b.g, on, &st);
    ASSERT_FALSE(lod.rgba.empty());
    double covered = 0.0;
    for (auto& p : full.rgba) covered += p.a;
    EXPECT_GT(covered, 4.0) << "the edge strand should be visible";
    float worst = 0.0f;
    for (size_t i = 0; i < full.rgba.size(); ++i) worst = std::max(worst, std::abs(full.rgba[i].a - lod.rgba[i].a));
    EXPECT_LT(worst, 1e-4f) << "level of detail changed the visible edge strand";
    EXPECT_EQ(st.lod_culled, 1u) << "the strand wholly outside the view should be culled";
    EXPECT_EQ(st.lod_strands, 1u);
}

}  // namespace
}  // namespace ff
