// The CPU BVH: structural invariants, closest hits against brute force, degenerate input, quality.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "accel/bvh.h"
#include "accel/intersect.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::data_dir;

struct TreeStats {
    size_t leaves = 0;
    uint32_t max_leaf = 0;
    uint32_t max_depth = 0;
    double sah = 0.0;  // expected cost with C_trav = C_tri = 1, relative to the root's area
};

float half_area(glm::vec3 lo, glm::vec3 hi) {
    glm::vec3 e = hi - lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

bool contains(const gpu::GpuBvhNode& outer, glm::vec3 lo, glm::vec3 hi) {
    return glm::all(glm::lessThanEqual(glm::vec3(outer.lo), lo)) &&
           glm::all(glm::greaterThanEqual(glm::vec3(outer.hi), hi));
}

// Checks every invariant documented in accel/bvh.h and returns shape statistics.
TreeStats check_bvh(const Bvh& bvh, std::span<const glm::vec3> tris) {
    TreeStats s;
    const size_t n = tris.size() / 3;
    EXPECT_EQ(bvh.prims.size(), n);
    if (n == 0) {
        EXPECT_EQ(bvh.nodes.size(), 1u);
        EXPECT_TRUE(bvh_is_empty(bvh));
        return s;
    }
    EXPECT_FALSE(bvh_is_empty(bvh));
    EXPECT_LE(bvh.nodes.size(), 2 * n - 1);
    std::vector<uint32_t> seen_prim(n, 0);
    std::vector<uint32_t> seen_node(bvh.nodes.size(), 0);
    const float root_area = std::max(half_area(glm::vec3(bvh.nodes[0].lo), glm::vec3(bvh.nodes[0].hi)), 1e-30f);
    struct Item {
        uint32_t node, depth;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        if (it.node >= bvh.nodes.size()) {
            ADD_FAILURE() << "node index " << it.node << " out of range";
            continue;
        }
        ++seen_node[it.node];
        s.max_depth = std::max(s.max_depth, it.depth);
        const gpu::GpuBvhNode& node = bvh.nodes[it.node];
        const uint32_t count = bvh_count(node), first = bvh_left_or_first(node);
        const float area = half_area(glm::vec3(node.lo), glm::vec3(node.hi)) / root_area;
        if (count > 0) {
            ++s.leaves;
            s.max_leaf = std::max(s.max_leaf, count);
            s.sah += double(area) * count;
            EXPECT_LE(count, kBvhMaxLeafSize);
            EXPECT_LE(size_t(first) + count, bvh.prims.size());
            for (uint32_t i = first; i < first + count && i < bvh.prims.size(); ++i) {
                const uint32_t id = bvh.prims[i];
                if (id >= n) {
                    ADD_FAILURE() << "triangle id " << id << " out of range";
                    continue;
                }
                ++seen_prim[id];
                const glm::vec3 a = tris[3 * id], b = tris[3 * id + 1], c = tris[3 * id + 2];
                EXPECT_TRUE(contains(node, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))))
                    << "leaf " << it.node << " does not contain triangle " << id;
            }
        } else {
            s.sah += area;  // one traversal step
            EXPECT_GT(first, it.node) << "children must follow their parent";
            EXPECT_LT(size_t(first) + 1, bvh.nodes.size());
            if (size_t(first) + 1 >= bvh.nodes.size()) continue;
            for (uint32_t c : {first, first + 1})
                EXPECT_TRUE(contains(node, glm::vec3(bvh.nodes[c].lo), glm::vec3(bvh.nodes[c].hi)))
                    << "node " << it.node << " does not contain child " << c;
            stack.push_back({first, it.depth + 1});
            stack.push_back({first + 1, it.depth + 1});
        }
    }
    for (size_t i = 0; i < n; ++i) EXPECT_EQ(seen_prim[i], 1u) << "triangle " << i;
    for (size_t i = 0; i < seen_node.size(); ++i) EXPECT_EQ(seen_node[i], 1u) << "node " << i << " reachability";
    EXPECT_EQ(bvh.nodes.size(), 2 * s.leaves - 1);
    EXPECT_LE(s.max_depth, kBvhMaxDepth);
    return s;
}

std::vector<glm::vec3> random_soup(size_t count, float size, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f), off(-size, size);
    std::vector<glm::vec3> v;
    v.reserve(3 * count);
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 c(pos(rng), pos(rng), pos(rng));
        for (int k = 0; k < 3; ++k) v.push_back(c + glm::vec3(off(rng), off(rng), off(rng)));
    }
    return v;
}

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        glm::vec3 d(g(rng), g(rng), g(rng));
        if (glm::length(d) > 1e-3f) return glm::normalize(d);
    }
}

// Compares BVH and brute-force closest hits; returns the number of rays that hit.
size_t compare_rays(const Bvh& bvh, std::span<const glm::vec3> tris, const std::vector<glm::vec3>& origins,
                    const std::vector<glm::vec3>& dirs, float tmin, float tmax) {
    size_t hits = 0;
    for (size_t i = 0; i < origins.size(); ++i) {
        const auto a = bvh_closest_hit(bvh, tris, origins[i], dirs[i], tmin, tmax);
        const auto b = brute_force_closest_hit(tris, origins[i], dirs[i], tmin, tmax);
        EXPECT_EQ(a.has_value(), b.has_value()) << "ray " << i;
        if (!a || !b) continue;
        ++hits;
        if (a->prim == b->prim) {
            // Same triangle, same arithmetic: bit-identical.
            EXPECT_EQ(a->t, b->t) << "ray " << i;
            EXPECT_EQ(a->u, b->u);
            EXPECT_EQ(a->v, b->v);
        } else {
            // A tie (ray through a shared edge or coincident triangles): the distances must agree.
            EXPECT_NEAR(a->t, b->t, 1e-5f * std::max(1.0f, b->t)) << "ray " << i << " prims " << a->prim << " vs "
                                                                << b->prim;
        }
    }
    return hits;
}

TEST(Intersect, TriangleHitAndBarycentrics) {
    const glm::vec3 v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 0);
    float t = -1, u = -1, v = -1;
    ASSERT_TRUE(intersect_ray_triangle({0.25f, 0.5f, 2.0f}, {0, 0, -1}, v0, v1, v2, 0.0f, 10.0f, t, u, v));
    EXPECT_FLOAT_EQ(t, 2.0f);
    EXPECT_FLOAT_EQ(u, 0.25f);
    EXPECT_FLOAT_EQ(v, 0.5f);
    // Two-sided: from behind too.
    ASSERT_TRUE(intersect_ray_triangle({0.25f, 0.25f, -3.0f}, {0, 0, 2}, v0, v1, v2, 0.0f, 10.0f, t, u, v));
    EXPECT_FLOAT_EQ(t, 1.5f);
    // Outside, behind tmin, beyond tmax, parallel: misses leave the outputs alone.
    t = 42.0f;
    EXPECT_FALSE(intersect_ray_triangle({0.8f, 0.8f, 1.0f}, {0, 0, -1}, v0, v1, v2, 0.0f, 10.0f, t, u, v));
    EXPECT_FALSE(intersect_ray_triangle({0.2f, 0.2f, 1.0f}, {0, 0, 1}, v0, v1, v2, 0.0f, 10.0f, t, u, v));
    EXPECT_FALSE(intersect_ray_triangle({0.2f, 0.2f, 1.0f}, {0, 0, -1}, v0, v1, v2, 0.0f, 0.5f, t, u, v));
    EXPECT_FALSE(intersect_ray_triangle({0.2f, 0.2f, 0.0f}, {1, 0, 0}, v0, v1, v2, -10.0f, 10.0f, t, u, v));
    EXPECT_FALSE(intersect_ray_triangle({0, 0, 1}, {0, 0, -1}, v0, v0, v2, 0.0f, 10.0f, t, u, v));  // zero area
    EXPECT_EQ(t, 42.0f);
}

TEST(Intersect, BoxSlabs) {
    const glm::vec3 lo(-1.0f), hi(1.0f);
    float enter = 0;
    glm::vec3 dir(1, 0, 0);
    EXPECT_TRUE(intersect_ray_box({-5, 0, 0}, ray_inverse_direction(dir), lo, hi, 0.0f, 100.0f, enter));
    EXPECT_FLOAT_EQ(enter, 4.0f);
    EXPECT_TRUE(intersect_ray_box({0, 0, 0}, ray_inverse_direction(dir), lo, hi, 0.0f, 100.0f, enter));
    EXPECT_FLOAT_EQ(enter, 0.0f);  // inside: entry clamps to tmin
    EXPECT_FALSE(intersect_ray_box({-5, 0, 0}, ray_inverse_direction(dir), lo, hi, 0.0f, 3.9f, enter));
    EXPECT_FALSE(intersect_ray_box({-5, 2, 0}, ray_inverse_direction(dir), lo, hi, 0.0f, 100.0f, enter));
    EXPECT_FALSE(intersect_ray_box({5, 0, 0}, ray_inverse_direction(dir), lo, hi, 0.0f, 100.0f, enter));
    // Parallel axes: origins on a face (either one) or inside a flat box's plane count as inside, no NaN.
    const glm::vec3 inv = ray_inverse_direction(dir);
    EXPECT_TRUE(std::isfinite(inv.y) && std::isfinite(inv.z));
    EXPECT_TRUE(intersect_ray_box({-5, 1, 0}, inv, lo, hi, 0.0f, 100.0f, enter));
    EXPECT_FLOAT_EQ(enter, 4.0f);
    EXPECT_TRUE(intersect_ray_box({-5, -1, 0}, inv, lo, hi, 0.0f, 100.0f, enter));
    EXPECT_TRUE(intersect_ray_box({-5, 0, 0}, inv, glm::vec3(-1, 0, -1), glm::vec3(1, 0, 1), 0.0f, 100.0f, enter));
    EXPECT_FLOAT_EQ(enter, 4.0f);
    EXPECT_FALSE(intersect_ray_box({-5, 1.0000001f, 0}, inv, lo, hi, 0.0f, 100.0f, enter));
    // Inverted boxes are rejected on parallel axes only; the empty BVH is recognized by its root instead.
    EXPECT_FALSE(intersect_ray_box({-5, 0, 0}, inv, glm::vec3(1e30f), glm::vec3(-1e30f), 0.0f, 1e30f, enter));
}

TEST(Bvh, EmptyInput) {
    Bvh bvh = build_bvh({});
    check_bvh(bvh, {});
    EXPECT_EQ(bvh_count(bvh.nodes[0]), 0u);
    EXPECT_EQ(bvh_left_or_first(bvh.nodes[0]), 0u);
    EXPECT_GT(bvh.nodes[0].lo.x, bvh.nodes[0].hi.x);  // inverted box
    EXPECT_FALSE(bvh_closest_hit(bvh, {}, glm::vec3(0), {0, 0, 1}, 0.0f, 1e30f));
    EXPECT_FALSE(brute_force_closest_hit({}, glm::vec3(0), {0, 0, 1}, 0.0f, 1e30f));
}

TEST(Bvh, SingleTriangle) {
    const std::vector<glm::vec3> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    Bvh bvh = build_bvh(tri);
    check_bvh(bvh, tri);
    ASSERT_EQ(bvh.nodes.size(), 1u);
    EXPECT_EQ(bvh_count(bvh.nodes[0]), 1u);
    auto hit = bvh_closest_hit(bvh, tri, {0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 100.0f);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->prim, 0u);
    EXPECT_FLOAT_EQ(hit->t, 1.0f);
    EXPECT_FALSE(bvh_closest_hit(bvh, tri, {2.0f, 2.0f, 1.0f}, {0, 0, -1}, 0.0f, 100.0f));
}

TEST(Bvh, IdenticalTriangles) {
    std::vector<glm::vec3> tris;
    for (int i = 0; i < 1000; ++i) tris.insert(tris.end(), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    Bvh bvh = build_bvh(tris);
    TreeStats s = check_bvh(bvh, tris);
    EXPECT_LE(s.max_leaf, kBvhMaxLeafSize);
    EXPECT_LE(s.max_depth, 10u);  // middle-by-index splits: log2(1000 / 8) levels and a bit
    auto hit = bvh_closest_hit(bvh, tris, {0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 100.0f);
    ASSERT_TRUE(hit);
    EXPECT_FLOAT_EQ(hit->t, 1.0f);
}

TEST(Bvh, ZeroAreaTriangles) {
    // Points and segments mixed with a real triangle: built, contained, never hit.
    std::vector<glm::vec3> tris = random_soup(200, 0.1f, 7);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
    for (int i = 0; i < 300; ++i) {
        glm::vec3 p(pos(rng), pos(rng), pos(rng)), q(pos(rng), pos(rng), pos(rng));
        if (i % 2) tris.insert(tris.end(), {p, p, p});
        else tris.insert(tris.end(), {p, q, 0.5f * (p + q)});
    }
    Bvh bvh = build_bvh(tris);
    check_bvh(bvh, tris);
    std::vector<glm::vec3> origins, dirs;
    for (int i = 0; i < 2000; ++i) {
        origins.push_back(3.0f * random_unit(rng));
        dirs.push_back(glm::normalize(glm::vec3(pos(rng), pos(rng), pos(rng)) * 0.8f - origins.back()));
    }
    compare_rays(bvh, tris, origins, dirs, 0.0f, 1e30f);
    for (size_t i = 0; i < origins.size(); ++i) {
        auto hit = bvh_closest_hit(bvh, tris, origins[i], dirs[i], 0.0f, 1e30f);
        if (hit) {
            EXPECT_LT(hit->prim, 200u) << "hit a zero-area triangle";
        }
    }
}

TEST(Bvh, RandomSoupMatchesBruteForce) {
    const std::vector<glm::vec3> tris = random_soup(3000, 0.08f, 1);
    Bvh bvh = build_bvh(tris);
    check_bvh(bvh, tris);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> pos(-1.5f, 1.5f), unit(0.0f, 1.0f);
    std::vector<glm::vec3> origins, dirs;
    for (int i = 0; i < 10000; ++i) {
        origins.emplace_back(pos(rng), pos(rng), pos(rng));  // inside and around the soup
        glm::vec3 d = random_unit(rng);
        if (i % 10 == 0) d = glm::vec3(0.0f);  // axis-aligned rays exercise the tiny-direction guard
        if (i % 10 == 0) d[i % 3] = unit(rng) < 0.5f ? -1.0f : 1.0f;
        dirs.push_back(d * (0.5f + unit(rng)));  // unnormalized on purpose
    }
    const size_t hits = compare_rays(bvh, tris, origins, dirs, 0.0f, 1e30f);
    EXPECT_GT(hits, 2000u);
    // A bounded interval, as shadow rays use.
    compare_rays(bvh, tris, origins, dirs, 0.1f, 0.7f);
}

TEST(Bvh, TeapotMatchesBruteForce) {
    const fs::path p = data_dir() / "teapot.gltf";
    FF_REQUIRE_FILE(p);
    auto meshes = load_gltf(p);
    ASSERT_TRUE(meshes) << meshes.error().message;
    std::vector<glm::vec3> tris;
    Bounds bounds;
    for (const Mesh& m : *meshes)
        for (uint32_t i : m.indices) {
            tris.push_back(m.positions[i]);
            bounds.grow(m.positions[i]);
        }
    ASSERT_EQ(tris.size(), 3u * 9128u);
    Bvh bvh = build_bvh(tris);
    TreeStats s = check_bvh(bvh, tris);
    EXPECT_LE(s.max_depth, 40u);

    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const float radius = glm::length(bounds.extent());
    std::vector<glm::vec3> origins, dirs;
    for (int i = 0; i < 10000; ++i) {
        const glm::vec3 target = bounds.lo + bounds.extent() * glm::vec3(unit(rng), unit(rng), unit(rng));
        origins.push_back(bounds.center() + radius * random_unit(rng));
        dirs.push_back(glm::normalize(target - origins.back()));
    }
    const size_t hits = compare_rays(bvh, tris, origins, dirs, 0.0f, 1e30f);
    EXPECT_GT(hits, 3000u);
}

TEST(Bvh, DepthBoundedOnPathologicalInput) {
    // Geometrically spaced triangles make SAH peel off one triangle per level; the depth limit must
    // switch to median splits and keep every leaf within kBvhMaxDepth.
    std::vector<glm::vec3> tris;
    float x = 1.0f;
    for (int i = 0; i < 180; ++i, x *= 1.6f) tris.insert(tris.end(), {{x, 0, 0}, {x * 1.01f, 0, 0}, {x, x * 0.01f, 0}});
    Bvh bvh = build_bvh(tris);
    TreeStats s = check_bvh(bvh, tris);
    EXPECT_LE(s.max_depth, kBvhMaxDepth);
    auto hit = bvh_closest_hit(bvh, tris, {1.0f + 1e-3f, 1e-3f, 1.0f}, {0, 0, -1}, 0.0f, 10.0f);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->prim, 0u);
}

TEST(Bvh, SahSeparatesClustersAndStaysCompact) {
    // Two far-apart clusters: the root must split between them.
    std::vector<glm::vec3> tris = random_soup(500, 0.02f, 11);
    std::vector<glm::vec3> other = random_soup(500, 0.02f, 12);
    for (glm::vec3& p : other) p += glm::vec3(100.0f, 0, 0);
    tris.insert(tris.end(), other.begin(), other.end());
    Bvh bvh = build_bvh(tris);
    TreeStats s = check_bvh(bvh, tris);
    const uint32_t left = bvh_left_or_first(bvh.nodes[0]);
    ASSERT_EQ(bvh_count(bvh.nodes[0]), 0u);
    const float lhi = bvh.nodes[left].hi.x, rlo = bvh.nodes[left + 1].lo.x;
    const float llo = bvh.nodes[left].lo.x, rhi = bvh.nodes[left + 1].hi.x;
    EXPECT_TRUE((lhi < 50.0f && rlo > 50.0f) || (rhi < 50.0f && llo > 50.0f))
        << "root split does not separate clusters";

    // Uniform small triangles: leaves are well filled, the tree is not degenerate, and the SAH cost
    // is far below a single leaf's (n triangle tests).
    const size_t n = tris.size() / 3;
    EXPECT_GE(s.leaves, n / kBvhMaxLeafSize);
    EXPECT_LE(s.leaves, n);
    EXPECT_LE(s.max_leaf, kBvhMaxLeafSize);
    EXPECT_LT(s.max_depth, 30u);
    EXPECT_LT(s.sah, 0.05 * double(n));
}

TEST(Bvh, BuildsHundredThousandTrianglesQuickly) {
    const std::vector<glm::vec3> tris = random_soup(100000, 0.01f, 21);
    const auto t0 = std::chrono::steady_clock::now();
    Bvh bvh = build_bvh(tris);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty("build_ms_100k", std::to_string(seconds * 1e3));
    // The requirement is "well under 1 s" at -O2 on one core; sanitizer builds are several times slower,
    // so this bound is generous and the optimized figure is measured separately.
    EXPECT_LT(seconds, 3.0);
    TreeStats s = check_bvh(bvh, tris);
    EXPECT_LE(s.max_leaf, kBvhMaxLeafSize);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
    std::vector<glm::vec3> origins, dirs;
    for (int i = 0; i < 300; ++i) {
        origins.push_back(2.0f * random_unit(rng));
        dirs.push_back(glm::vec3(pos(rng), pos(rng), pos(rng)) - origins.back());
    }
    compare_rays(bvh, tris, origins, dirs, 0.0f, 1e30f);
}

}  // namespace
}  // namespace ff
