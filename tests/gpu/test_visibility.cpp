// Tiled strand visibility (engine/render/tile_pass.h): sub-pixel coverage masks against geometry, and
// tiling that nothing in the image can see.
//
// The camera is square_camera: 1000 units away with a narrow field of view, so one world unit is one
// pixel (to 1e-5) and strands at z = 0 .. 0.1 are parallel to the image at depths that order them.
// Pixel (x, y) covers world x in [-W/2 + x, -W/2 + x + 1] and y in [H/2 - y - 1, H/2 - y].
#include <cmath>
#include <random>

#include "builders.h"
#include "ff_shared.h"

namespace ff {
namespace {

using test::GeoBuilder;
using test::matte_scene;
using test::render;

constexpr uint32_t W = 32, H = 32;

RenderSettings with(Visibility v, Method m = Method::blend) {
    RenderSettings s = test::fast_settings();
    s.visibility = v;
    s.method = m;
    s.max_per_pixel = 128;
    return s;
}

// World x of a pixel column's left edge.
float column_x(float x) { return -0.5f * float(W) + x; }

// A vertical strand at world x (centre) and depth z, of the given width, longer than the image.
void vertical(GeoBuilder& b, float x, float z, float width, uint32_t mat, float transparency = 0.0f) {
    b.strand(test::line({x, -0.5f * H - 4.0f, z}, {x, 0.5f * H + 4.0f, z}, 8), width, glm::vec3(1.0f), transparency,
             mat);
}

const glm::vec4& px(const FrameImage& img, uint32_t x, uint32_t y) { return img.rgba[size_t(y) * img.width + x]; }

double max_difference(const FrameImage& a, const FrameImage& b) {
    double d = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 4; ++c) d = std::max(d, double(std::abs(a.rgba[i][c] - b.rgba[i][c])));
    return d;
}

class Visibility_ : public test::GpuTest {};

// Two strands side by side, each covering exactly half of a pixel column: together they cover it.
// The A-buffer sees that (their masks do not overlap); independent coverage (Eq. 13.5) blends them as
// if they overlapped at random: 1 - 0.5 x 0.5 = 0.75.
TEST_F(Visibility_, AbuttingHalvesCoverThePixel) {
    GeoBuilder b;
    uint32_t m = b.material(glm::vec3(1.0f));
    const float c = column_x(10.0f);
    vertical(b, c + 0.25f, 0.01f, 0.5f, m);
    vertical(b, c + 0.75f, 0.0f, 0.5f, m);
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    const FrameImage mask = render(s, b.g, with(Visibility::mask));
    const FrameImage indep = render(s, b.g, with(Visibility::independent));
    const FrameImage lists = render(s, b.g, with(Visibility::lists));
    for (uint32_t y = 4; y < H - 4; ++y) {
        EXPECT_NEAR(px(mask, 10, y).a, 1.0f, 0.005f) << "row " << y;
        EXPECT_NEAR(px(indep, 10, y).a, 0.75f, 0.005f) << "row " << y;
        EXPECT_NEAR(px(lists, 10, y).a, 0.75f, 0.005f) << "row " << y;
        EXPECT_LT(px(mask, 9, y).a, 1e-4f);
        EXPECT_LT(px(mask, 11, y).a, 1e-4f);
    }
}

// An identical strand exactly behind another is hidden by it: its colour does not reach the image.
TEST_F(Visibility_, IdenticalStrandBehindIsInvisible) {
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    GeoBuilder front;
    uint32_t red = front.material(glm::vec3(1.0f, 0.0f, 0.0f));
    vertical(front, column_x(12.3f), 0.02f, 0.6f, red);
    GeoBuilder both = front;
    uint32_t green = both.material(glm::vec3(0.0f, 1.0f, 0.0f));
    vertical(both, column_x(12.3f), 0.0f, 0.6f, green);
    const FrameImage alone = render(s, front.g, with(Visibility::mask));
    const FrameImage mask = render(s, both.g, with(Visibility::mask));
    const FrameImage indep = render(s, both.g, with(Visibility::independent));
    EXPECT_LT(max_difference(alone, mask), 2e-3) << test::dump_images("identical_behind", mask, &alone);
    // The test can fail: blended independently, the green one shows through the red one's gaps.
    EXPECT_GT(max_difference(alone, indep), 0.05);
}

// Two strands at exactly the same place and depth, one red and one green: their fragments tie in depth, as two
// segments' fragments do at their shared joint. The lists' resolve orders ties by the fragments' colour bits, so
// the image does not depend on which strand the scene lists first (which decides the order of the lists).
TEST_F(Visibility_, ListsResolveTiesWhateverTheSubmissionOrder) {
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    auto pair = [](bool red_first, float red_z) {
        GeoBuilder b;
        const uint32_t red = b.material(glm::vec3(1.0f, 0.0f, 0.0f)), green = b.material(glm::vec3(0.0f, 1.0f, 0.0f));
        for (int k = 0; k < 2; ++k) {
            const bool r = (k == 0) == red_first;
            vertical(b, column_x(12.3f), r ? red_z : 0.0f, 0.6f, r ? red : green);
        }
        return b.g;
    };
    RenderSettings lists = with(Visibility::lists);
    lists.spatial_order = false;  // the scene's order is the submission order
    const FrameImage a = render(s, pair(true, 0.0f), lists), b = render(s, pair(false, 0.0f), lists);
    EXPECT_EQ(max_difference(a, b), 0.0) << test::dump_images("ties", a, &b);
    // The test can fail: which of the two is blended last shows (red in front of green, or green in front).
    const FrameImage red_front = render(s, pair(true, 0.01f), lists), green_front = render(s, pair(true, -0.01f), lists);
    EXPECT_GT(max_difference(red_front, green_front), 0.05);
}

// A strand far thinner than the sample spacing (0.02 px) still counts with its exact area.
TEST_F(Visibility_, ThinStrandKeepsItsArea) {
    for (float w : {0.02f, 0.1f, 0.3f}) {
        GeoBuilder b;
        uint32_t m = b.material(glm::vec3(1.0f));
        vertical(b, column_x(7.4f), 0.0f, w, m);
        vertical(b, column_x(20.93f), 0.0f, w, m);  // straddling a pixel edge
        const FrameImage img = render(matte_scene(test::square_camera(W, H, float(W))), b.g, with(Visibility::mask));
        for (uint32_t y = 4; y < H - 4; ++y) {
            EXPECT_NEAR(px(img, 7, y).a, w, 1e-3f * w + 1e-5f) << "width " << w << " row " << y;
            EXPECT_NEAR(px(img, 20, y).a + px(img, 21, y).a, w, 1e-3f * w + 1e-5f) << "width " << w << " row " << y;
        }
    }
}

// Random opaque strands crossing a 4 x 4 pixel window at distinct depths, against a supersampled CPU
// reference (256 x 256 samples per pixel, nearest strand wins): the A-buffer converges on it to within
// its 8 x 8 masks' resolution; independent coverage does not.
TEST_F(Visibility_, RandomStrandsMatchSupersampledVisibility) {
    struct S {
        glm::vec2 p, d;  // a point on the centre line and its unit direction (image plane, world units)
        float w, z;
        glm::vec3 colour;
    };
    double mask_err_sum = 0.0, indep_err_sum = 0.0, mask_err_max = 0.0;
    int pixels = 0;
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int trial = 0; trial < 6; ++trial) {
        std::vector<S> strands;
        GeoBuilder b;
        const glm::vec2 centre(column_x(14.0f) + 2.0f, 0.0f);  // the window: pixels 14..17 x 14..17
        for (int i = 0; i < 12; ++i) {
            float a = 6.2831853f * u(rng);
            S s{centre + glm::vec2(u(rng) - 0.5f, u(rng) - 0.5f) * 4.0f, {std::cos(a), std::sin(a)},
                0.15f + 0.6f * u(rng), 0.1f * float(i) / 12.0f, {u(rng), u(rng), u(rng)}};
            strands.push_back(s);
            uint32_t m = b.material(s.colour);
            glm::vec2 e0 = s.p - 12.0f * s.d, e1 = s.p + 12.0f * s.d;
            b.strand(test::line({e0.x, e0.y, s.z}, {e1.x, e1.y, s.z}, 6), s.w, glm::vec3(1.0f), 0.0f, m);
        }
        Scene sc = matte_scene(test::square_camera(W, H, float(W)));
        const FrameImage mask = render(sc, b.g, with(Visibility::mask));
        const FrameImage indep = render(sc, b.g, with(Visibility::independent));
        for (uint32_t y = 14; y < 18; ++y) {
            for (uint32_t x = 14; x < 18; ++x) {
                glm::dvec3 ref(0.0);
                const int n = 256;
                for (int j = 0; j < n; ++j) {
                    for (int i = 0; i < n; ++i) {
                        glm::vec2 q(column_x(float(x) + (i + 0.5f) / n), 0.5f * H - float(y) - (j + 0.5f) / n);
                        const S* best = nullptr;
                        for (const S& s : strands) {
                            glm::vec2 r = q - s.p;
                            if (std::abs(r.x * s.d.y - r.y * s.d.x) <= 0.5f * s.w && (!best || s.z > best->z)) best = &s;
                        }
                        if (best) ref += glm::dvec3(best->colour);
                    }
                }
                ref /= double(n) * n;
                double em = 0.0, ei = 0.0;
                for (int c = 0; c < 3; ++c) {
                    em = std::max(em, std::abs(double(px(mask, x, y)[c]) - ref[c]));
                    ei = std::max(ei, std::abs(double(px(indep, x, y)[c]) - ref[c]));
                }
                mask_err_sum += em;
                indep_err_sum += ei;
                mask_err_max = std::max(mask_err_max, em);
                ++pixels;
            }
        }
    }
    const double mask_mean = mask_err_sum / pixels, indep_mean = indep_err_sum / pixels;
    std::printf("  mask: mean %.4f max %.4f; independent: mean %.4f (per-pixel max channel error)\n", mask_mean,
                mask_err_max, indep_mean);
    EXPECT_LT(mask_mean, 0.02);
    EXPECT_LT(mask_err_max, 0.08);
    EXPECT_LT(mask_mean, 0.5 * indep_mean);
}

// Strands at distinct depths, some along tile borders and through tile corners, many piled into one
// tile (more entries than a batch, more fragments than a batch stores): tiles resolved front to back
// give the untiled per-pixel lists' image, for every method.
GeoBuilder tiling_scene() {
    GeoBuilder b;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    float z = 0.0f;
    auto add = [&](glm::vec2 a, glm::vec2 c, float w) {
        uint32_t m = b.material(glm::vec3(u(rng), u(rng), u(rng)));
        b.strand(test::line({a.x, a.y, z}, {c.x, c.y, z}, 5), w, glm::vec3(1.0f), 0.3f * u(rng), m);
        // Far enough apart that every pixel orders them alike by view depth (tiles) and by distance
        // along its ray (lists): over a pixel the distance varies by 1/1000 of the lateral offset.
        z += 0.05f;
    };
    const float x0 = column_x(0.0f), y0 = 0.5f * H;  // world position of pixel corner (0, 0)
    auto at = [&](float x, float y) { return glm::vec2(x0 + x, y0 - y); };
    add(at(8.0f, -2.0f), at(8.0f, 34.0f), 0.7f);     // along a tile border
    add(at(-2.0f, 16.0f), at(34.0f, 16.0f), 0.4f);   // along another
    add(at(0.0f, 0.0f), at(32.0f, 32.0f), 0.9f);     // through tile corners
    add(at(32.0f, 0.0f), at(0.0f, 32.0f), 0.25f);
    // One segment across more than three tiles: binned by the footprint walk, not from its compact tile set
    // (strand_bin.comp); the others span at most 3 x 3 tiles.
    {
        const glm::vec2 a = at(-2.0f, 29.0f), c = at(34.0f, 26.0f);
        b.strand(test::line({a.x, a.y, z}, {c.x, c.y, z}, 1), 0.6f, glm::vec3(1.0f), 0.2f, b.material(glm::vec3(0.9f, 0.4f, 0.1f)));
        z += 0.05f;
    }
    for (int i = 0; i < 300; ++i) {  // piled into the tile (2, 1)
        glm::vec2 c = at(16.0f + 8.0f * u(rng), 8.0f + 8.0f * u(rng));
        float a = 6.2831853f * u(rng);
        glm::vec2 d(std::cos(a), std::sin(a));
        add(c - 3.0f * d, c + 3.0f * d, 0.05f + 0.5f * u(rng));
    }
    return b;
}

TEST_F(Visibility_, TilingIsInvisible) {
    GeoBuilder b = tiling_scene();
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    for (Method m : {Method::blend, Method::unsorted, Method::zbuffer, Method::wboit}) {
        FrameStats st;
        const FrameImage tiled = render(s, b.g, with(Visibility::independent, m), &st);
        const FrameImage lists = render(s, b.g, with(Visibility::lists, m));
        // Blending stops a pixel once its transmittance is below FF_TILE_DONE_T: what is behind it then
        // changes it by less than that (the intensities here are at most 1). The others never stop.
        const bool stops = m == Method::blend || m == Method::unsorted;
        EXPECT_LT(max_difference(tiled, lists), stops ? FF_TILE_DONE_T + 1e-4 : 1e-4) << "method " << int(m) << " "
                                                      << test::dump_images("tiling_" + std::to_string(int(m)), tiled, &lists);
        EXPECT_GT(st.tile_batches, st.tiles) << "the piled tile needs several batches";
        EXPECT_EQ(st.entry_overflow, 0u);
    }
}

// The first sort orders only each tile's front entries (RenderSettings::tile_sort_prefix); a tile that needs more
// is sorted in full and resolved again. Nothing of that shows: the image is the full sort's, exactly, for both
// visibilities and both ordered methods, whether tiles stop inside their sorted front or need a redo.
TEST_F(Visibility_, SortedFrontRunningOutIsInvisible) {
    GeoBuilder b = tiling_scene();
    // Opaque strands in front of the piled tile (2, 1), wide enough to fill it: it stops within its front.
    for (int i = 0; i < 20; ++i) {
        const float y = 0.5f * H - 7.0f - 0.5f * float(i);
        const float z = 20.0f + 0.01f * float(i);  // nearer the eye (at +z) than the pile
        b.strand(test::line({column_x(15.0f), y, z}, {column_x(25.0f), y, z}, 2),
                 2.0f, glm::vec3(1.0f), 0.0f, b.material(glm::vec3(0.3f, 0.6f, 0.2f)));
    }
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    for (Visibility v : {Visibility::mask, Visibility::independent}) {
        for (Method m : {Method::blend, Method::unsorted}) {
            RenderSettings all = with(v, m), front = with(v, m);
            all.tile_sort_prefix = 0;
            front.tile_sort_prefix = 8;  // tiles of more than 16 entries sort their first 8 only
            FrameStats st_all, st_front;
            const FrameImage a = render(s, b.g, all, &st_all);
            const FrameImage f = render(s, b.g, front, &st_front);
            EXPECT_EQ(max_difference(a, f), 0.0) << "visibility " << int(v) << " method " << int(m);
            EXPECT_EQ(st_all.tiles_redone, 0u);
            EXPECT_GT(st_front.tiles_redone, 0u) << "some tile must need more than its front";
            EXPECT_LT(st_front.tiles_redone, st_front.tiles);
            EXPECT_EQ(st_front.fragments, st_all.fragments) << "a redone tile counts its fragments once";
            EXPECT_GT(st_front.tiles_done, 0u) << "visibility " << int(v) << " method " << int(m);
        }
    }
}

// Binning leaves out a tile whose hairless surface lies wholly in front of a segment (tile_depth.comp): strands
// behind an opaque wall over the left half of the image make no entries there, and nothing shows it. The image is
// the one without those strands, exactly; strands in front of the wall, and one passing from behind it into the
// open, are resolved as the lists (which bin nothing) resolve them.
TEST_F(Visibility_, HairBehindTheSurfaceIsNotBinned) {
    Mesh wall;  // x in [-W/2 - 2, 0] (pixel columns 0..15: tiles 0 and 1), facing the eye at z = 5
    const float x0 = column_x(-2.0f), x1 = column_x(16.0f), y0 = -0.5f * H - 2.0f, y1 = 0.5f * H + 2.0f;
    wall.positions = {{x0, y0, 5.0f}, {x1, y0, 5.0f}, {x1, y1, 5.0f}, {x0, y1, 5.0f}};
    wall.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
    wall.indices = {0, 1, 2, 0, 2, 3};
    wall.color = glm::vec3(0.4f, 0.5f, 0.6f);
    GeoBuilder seen;
    seen.mesh(wall);
    uint32_t m = seen.material(glm::vec3(0.9f, 0.7f, 0.3f));
    vertical(seen, column_x(20.4f), 0.0f, 0.7f, m);  // in the open
    vertical(seen, column_x(6.6f), 10.0f, 0.7f, m);  // in front of the wall
    seen.strand(test::line({column_x(3.0f), 4.0f, 0.0f}, {column_x(28.0f), -6.0f, 0.0f}, 6), 0.6f, glm::vec3(1.0f),
                0.0f, m);  // from behind the wall into the open
    GeoBuilder all = seen;
    for (float x : {2.3f, 5.5f, 9.1f, 12.7f}) vertical(all, column_x(x), 0.0f, 0.5f, m);  // wholly behind the wall
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    for (Visibility v : {Visibility::mask, Visibility::independent}) {
        for (Method meth : {Method::blend, Method::unsorted, Method::zbuffer, Method::wboit}) {
            FrameStats st_all, st_seen;
            const FrameImage a = render(s, all.g, with(v, meth), &st_all);
            const FrameImage b = render(s, seen.g, with(v, meth), &st_seen);
            EXPECT_EQ(max_difference(a, b), 0.0) << "visibility " << int(v) << " method " << int(meth);
            EXPECT_EQ(st_all.tile_entries, st_seen.tile_entries) << "the hidden strands make no entries";
            EXPECT_GT(st_all.entries_occluded, st_seen.entries_occluded);
            EXPECT_GT(st_seen.entries_occluded, 0u) << "the crossing strand's tiles behind the wall";
            // Shading skips the segments no tile holds: the hidden strands' points are not shaded at all.
            EXPECT_EQ(st_all.points_relit, st_seen.points_relit) << "visibility " << int(v) << " method " << int(meth);
            if (v == Visibility::independent) {
                const bool stops = meth == Method::blend || meth == Method::unsorted;
                FrameStats st_lists;  // the per-pixel lists shade every point
                const FrameImage lists = render(s, all.g, with(Visibility::lists, meth), &st_lists);
                EXPECT_GT(st_lists.points_relit, st_all.points_relit);
                EXPECT_LT(max_difference(a, lists), stops ? FF_TILE_DONE_T + 1e-4 : 1e-4)
                    << "method " << int(meth) << " " << test::dump_images("occluded_" + std::to_string(int(meth)), a, &lists);
            }
        }
    }
    // The strand in front of the wall is drawn over it.
    const FrameImage a = render(s, all.g, with(Visibility::mask));
    EXPECT_GT(px(a, 6, 16).r, 0.3f + px(a, 1, 16).r) << "strand colour, not the wall's";
}

// A budget far below the frame's entries: the frame runs in bands of tile rows, with the same image;
// a row that alone exceeds the buffer drops entries, counted, without writing out of bounds (the
// validation layer watches).
TEST_F(Visibility_, BandsAndOverflowAreCounted) {
    GeoBuilder b = tiling_scene();
    Scene s = matte_scene(test::square_camera(W, H, float(W)));
    FrameStats one, banded, tight;
    RenderSettings rs = with(Visibility::mask);
    const FrameImage full = render(s, b.g, rs, &one);
    EXPECT_EQ(one.bands, 1u);
    // Add strands to every tile row so that the frame needs more than 4096 entries (the least budget).
    for (int i = 0; i < 1200; ++i) {
        float y = 0.5f * H - 0.5f - float(i % 32);
        b.strand(test::line({column_x(-1.0f), y, -1.0f}, {column_x(33.0f), y, -1.0f}, 1), 0.2f, glm::vec3(1.0f), 0.0f,
                 b.material(glm::vec3(0.5f)));
    }
    const FrameImage dense = render(s, b.g, rs, &one);
    rs.fragment_budget = 32u << 10;
    const FrameImage split = render(s, b.g, rs, &banded);
    EXPECT_GT(banded.bands, 1u);
    EXPECT_EQ(banded.entry_overflow, 0u);
    EXPECT_LT(max_difference(dense, split), 1e-6);
    // One row of tiles with more entries than the whole buffer.
    for (int i = 0; i < 5000; ++i)
        b.strand(test::line({column_x(-1.0f), 0.5f * H - 3.5f, -2.0f}, {column_x(33.0f), 0.5f * H - 3.5f, -2.0f}, 1),
                 0.1f, glm::vec3(1.0f), 0.0f, 0);
    render(s, b.g, rs, &tight);
    EXPECT_GT(tight.entry_overflow, 0u);
}

}  // namespace
}  // namespace ff
