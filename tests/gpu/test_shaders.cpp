// Shader unit tests: the engine's GLSL building blocks (shaders/include/*.glsl) run on the GPU through small
// test compute shaders (shaders/tests/*.comp, which #include the real headers and only marshal data) and are
// compared with C++ references: engine/accel/intersect.h and bvh.h, the GpuLight contract in ff_shared.h,
// engine/render/shading_reference.h, and an exact polygon-clipping coverage reference written below.
// Every case set is seeded, so a failure reproduces; tolerances are stated where they are checked.
#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "accel/bvh.h"
#include "accel/intersect.h"
#include "ff_shared.h"
#include "render/frame_constants.h"
#include "render/shading_reference.h"
#include "scene/shapes.h"
#include "support.h"
#include "vk/resources.h"

namespace ff {
namespace {

using test::context;

// One fixture per header under test; GpuTest fails a test on any validation message emitted during it.
class ShaderIntersect : public test::GpuTest {};
class ShaderBvh : public test::GpuTest {};
class ShaderShadow : public test::GpuTest {};
class ShaderShading : public test::GpuTest {};
class ShaderCoverage : public test::GpuTest {};

constexpr double kPi = std::numbers::pi;

// ------------------------------------------------------------------------------------------- harness

// The push constants of every test shader; each declares a prefix of these fields.
struct TestPush {
    uint32_t count = 0;  // cases, one thread each
    uint32_t mode = 0;
    uint32_t param0 = 0;
    uint32_t param1 = 0;
};

template <class T>
vk::Buffer gpu_array(const std::vector<T>& data) {
    auto b = vk::upload_new(context(), std::span<const T>(data), 0, "shader test data");
    FF_CHECK_MSG(b.has_value(), "cannot allocate a shader test buffer");  // environment failure, not a result
    return std::move(*b);
}

// Zero-filled, so that a thread that never writes shows up as a wrong result rather than stale data.
template <class T>
vk::Buffer gpu_output(size_t count) {
    return gpu_array(std::vector<T>(std::max<size_t>(count, 1)));
}

template <class T>
std::vector<T> read_back(const vk::Buffer& b, size_t count) {
    std::vector<T> out(count);
    if (count) vk::download(context(), b, out.data(), count * sizeof(T));
    return out;
}

// Runs test shader `name` (build/shaders/NAME.spv) with one thread per case and the given storage buffers
// at bindings 0, 1, ... in argument order. Records a failure and returns false if there is no pipeline.
template <class... Buffers>
bool run_shader(const char* name, const TestPush& push, const Buffers&... buffers) {
    auto pipe = vk::Pipeline::compute(
        context(), name, std::vector<VkDescriptorType>(sizeof...(Buffers), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
        sizeof(TestPush));
    if (!pipe) {
        ADD_FAILURE() << pipe.error().message;
        return false;
    }
    context().run([&](VkCommandBuffer cmd) {
        pipe->bind(cmd, {vk::Binding{&buffers}...});
        pipe->push(cmd, push);
        vkCmdDispatch(cmd, (push.count + FF_LINEAR_GROUP - 1) / FF_LINEAR_GROUP, 1, 1);
        // The results are read back by a copy or, for host-visible memory, directly through the mapping.
        VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        mb.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
        mb.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        mb.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_HOST_BIT;
        mb.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        di.memoryBarrierCount = 1;
        di.pMemoryBarriers = &mb;
        vkCmdPipelineBarrier2(cmd, &di);
    });
    return true;
}

// Collects the first few failure descriptions of a batch so that one bad kernel does not print 10,000 lines.
class Mismatches {
public:
    explicit Mismatches(const char* what) : what_(what) {}
    std::ostream& add() {
        ++count_;
        if (count_ <= kShown) {
            text_ << "\n  ";
            return text_;
        }
        return sink_;
    }
    uint32_t count() const { return count_; }
    std::string report() const { return std::to_string(count_) + " " + what_ + " mismatches; first:" + text_.str(); }

private:
    static constexpr uint32_t kShown = 8;
    const char* what_;
    uint32_t count_ = 0;
    std::ostringstream text_, sink_;
};

// ----------------------------------------------------------------------------------------- sampling

struct Rng {
    std::mt19937 gen;
    explicit Rng(uint32_t seed) : gen(seed) {}
    float uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(gen); }
    int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }
    bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(gen) < p; }
    glm::vec3 vec3(float a, float b) { return {uniform(a, b), uniform(a, b), uniform(a, b)}; }
    glm::vec3 unit() {
        std::normal_distribution<float> n;
        for (;;) {
            glm::vec3 v(n(gen), n(gen), n(gen));
            if (glm::dot(v, v) > 1e-6f) return glm::normalize(v);
        }
    }
};

glm::vec4 v4(glm::vec3 v, float w = 0.0f) { return glm::vec4(v, w); }
glm::vec4 v4(glm::vec2 a, glm::vec2 b) { return glm::vec4(a, b); }

double rel_err(double a, double ref) { return std::abs(a - ref) / std::max(std::abs(ref), 1e-30); }

// ----------------------------------------------------------------------------- 1, 2: intersections

// Where the ray's line meets the triangle's plane, in double and without any rejection: the ground truth
// that decides whether a case lies too close to an edge (or to the origin) for hit/miss to be well posed.
struct PlaneHit {
    bool valid = false;
    double t = 0, u = 0, v = 0;
    double edge_distance() const { return std::min({std::abs(u), std::abs(v), std::abs(1.0 - u - v)}); }
};

PlaneHit exact_plane_hit(glm::dvec3 o, glm::dvec3 d, glm::dvec3 v0, glm::dvec3 v1, glm::dvec3 v2) {
    glm::dvec3 e1 = v1 - v0, e2 = v2 - v0, p = glm::cross(d, e2);
    double det = glm::dot(e1, p);
    if (det == 0.0) return {};
    glm::dvec3 s = o - v0, q = glm::cross(s, e1);
    return {true, glm::dot(e2, q) / det, glm::dot(s, p) / det, glm::dot(d, q) / det};
}

// 10,000 random rays against random triangles of sizes from 1e-6 to 1e2 (positions, origins and distances
// scale with the triangle, so every case is equally well conditioned): the GPU must agree with
// intersect_ray_triangle on hit/miss except within 1e-5 (barycentric) of an edge or with the origin within
// 1e-5 of the plane, and on t within 1e-5 relative and u, v within 1e-5 for hits.
TEST_F(ShaderIntersect, Triangle) {
    constexpr uint32_t kCases = 10000;
    Rng rng(1);
    std::vector<glm::vec4> cases;
    cases.reserve(5 * kCases);
    for (uint32_t i = 0; i < kCases; ++i) {
        const float scale = std::pow(10.0f, rng.uniform(-6.0f, 2.0f));
        const glm::vec3 centre = scale * rng.vec3(-2.0f, 2.0f);
        const glm::vec3 v0 = centre + scale * rng.vec3(-1, 1), v1 = centre + scale * rng.vec3(-1, 1),
                        v2 = centre + scale * rng.vec3(-1, 1);
        const glm::vec3 o = centre + scale * rng.vec3(-3, 3);
        // Aim at a point around the triangle (barycentrics in [-0.1, 1]^2): about 40% hits.
        const glm::vec3 target = v0 + rng.uniform(-0.1f, 1.0f) * (v1 - v0) + rng.uniform(-0.1f, 1.0f) * (v2 - v0);
        glm::vec3 d = (target - o) * rng.uniform(0.3f, 3.0f) / scale;  // t is in units of |d|, not normalized
        if (rng.chance(0.1)) d = -d;  // behind the origin: a miss
        cases.insert(cases.end(), {v4(o), v4(d), v4(v0), v4(v1), v4(v2)});
    }
    vk::Buffer in = gpu_array(cases), out = gpu_output<glm::vec4>(kCases);
    ASSERT_TRUE(run_shader("test_intersect.comp", {kCases, 0}, in, out));
    const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, kCases);

    Mismatches bad("triangle");
    uint32_t hits = 0, misses = 0, ambiguous = 0;
    for (uint32_t i = 0; i < kCases; ++i) {
        const glm::vec3 o(cases[5 * i]), d(cases[5 * i + 1]), v0(cases[5 * i + 2]), v1(cases[5 * i + 3]),
            v2(cases[5 * i + 4]);
        float t = -1.0f, u = 0.0f, v = 0.0f;
        const bool cpu_hit = intersect_ray_triangle(o, d, v0, v1, v2, 0.0f, FLT_MAX, t, u, v);
        const glm::vec3 g(gpu[i]);
        const bool gpu_hit = g.x > 0.0f;  // the CPU interval is open at 0
        const PlaneHit exact = exact_plane_hit(o, d, v0, v1, v2);
        // |t| is compared with the distance scale of the case: |d| * t is a world distance.
        const double t_scale = glm::length(glm::dvec3(o - v0)) / glm::length(glm::dvec3(d));
        const bool ill_posed = !exact.valid || exact.edge_distance() < 1e-5 || std::abs(exact.t) < 1e-5 * t_scale;
        (cpu_hit ? hits : misses)++;
        if (cpu_hit != gpu_hit) {
            if (ill_posed) {
                ++ambiguous;
                continue;
            }
            bad.add() << "case " << i << ": cpu " << (cpu_hit ? "hit" : "miss") << " (t " << t << "), gpu t " << g.x
                      << ", exact t " << exact.t << " u " << exact.u << " v " << exact.v;
        } else if (cpu_hit && (rel_err(g.x, t) > 1e-5 || std::abs(g.y - u) > 1e-5 || std::abs(g.z - v) > 1e-5)) {
            bad.add() << "case " << i << ": cpu (t, u, v) = (" << t << ", " << u << ", " << v << "), gpu (" << g.x
                      << ", " << g.y << ", " << g.z << ")";
        }
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
    // The case mix must exercise both outcomes, and the edge exemption must stay an exception.
    EXPECT_GT(hits, kCases / 5);
    EXPECT_GT(misses, kCases / 5);
    EXPECT_LT(ambiguous, kCases / 200);
}

// Exit distance of intersect_ray_box, recomputed from its parts, to recognize grazing cases (entry == exit
// up to rounding) where hit/miss is not well posed.
float box_exit(glm::vec3 o, glm::vec3 inv, glm::vec3 lo, glm::vec3 hi, float tmax) {
    float n[3], f[3];
    for (int a = 0; a < 3; ++a) ray_slab(o[a], inv[a], lo[a], hi[a], n[a], f[a]);
    return std::min(std::min(std::min(f[0], f[1]), f[2]) * kBoxExitScale, tmax);
}

// 10,000 rays against random boxes (some flat): origins outside, inside and exactly on faces; directions with
// components that are exactly +-0, tiny (below and at kRayTinyDir) or just large enough not to count as
// parallel; finite and "infinite" tmax. intersect_box with ray_inverse_direction (mode 1) and with 1 / d as
// bvh.glsl computes it (mode 2) must both agree with intersect_ray_box: hit/miss except where entry and exit
// coincide within 1e-6 relative, and the entry distance within 1e-5 relative.
TEST_F(ShaderIntersect, Box) {
    constexpr uint32_t kCases = 10000;
    const float special[] = {0.0f, -0.0f, 1e-25f, -3e-21f, 1e-20f, -5e-19f, 2e-6f};
    Rng rng(2);
    std::vector<glm::vec4> cases;
    cases.reserve(4 * kCases);
    uint32_t parallel_cases = 0;
    for (uint32_t i = 0; i < kCases; ++i) {
        const glm::vec3 lo = rng.vec3(-2, 2);
        glm::vec3 ext = rng.vec3(0.01f, 2.0f);
        if (rng.chance(0.05)) ext[rng.integer(0, 2)] = 0.0f;  // a flat box (a leaf holding one axis-aligned triangle)
        const glm::vec3 hi = lo + ext;
        const glm::vec3 in_box = lo + glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)) * ext;
        glm::vec3 o;
        int face_axis = -1;
        switch (i % 4) {
            case 0: o = rng.vec3(-4, 4); break;
            case 1: o = lo + glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)) * ext; break;
            case 2:
                o = rng.chance(0.5) ? in_box : rng.vec3(-4, 4);
                face_axis = rng.integer(0, 2);
                o[face_axis] = rng.chance(0.5) ? lo[face_axis] : hi[face_axis];
                break;
            default: o = rng.vec3(-4, 4); break;
        }
        glm::vec3 d = (i % 4 == 3 || rng.chance(0.5)) ? in_box - o : rng.unit() * rng.uniform(0.2f, 5.0f);
        if (glm::dot(d, d) == 0.0f) d = rng.unit();
        if (rng.chance(0.35) || face_axis >= 0) {
            const int first = face_axis >= 0 && rng.chance(0.7) ? face_axis : rng.integer(0, 2);
            d[first] = special[rng.integer(0, 6)];
            if (rng.chance(0.3)) d[(first + 1 + rng.integer(0, 1)) % 3] = special[rng.integer(0, 6)];
            ++parallel_cases;
        }
        const float tmin = rng.chance(0.6) ? 0.0f : rng.uniform(0.0f, 2.0f);
        const float tmax = rng.chance(0.5) ? 1e30f : tmin + rng.uniform(0.01f, 5.0f);
        cases.insert(cases.end(), {v4(o, tmin), v4(d, tmax), v4(lo), v4(hi)});
    }
    vk::Buffer in = gpu_array(cases);
    for (uint32_t mode : {1u, 2u}) {
        SCOPED_TRACE(mode == 1 ? "inverse by ray_inverse_direction" : "inverse 1 / d");
        vk::Buffer out = gpu_output<glm::vec4>(kCases);
        ASSERT_TRUE(run_shader("test_intersect.comp", {kCases, mode}, in, out));
        const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, kCases);
        Mismatches bad("box");
        uint32_t hits = 0, ambiguous = 0;
        for (uint32_t i = 0; i < kCases; ++i) {
            const glm::vec3 o(cases[4 * i]), d(cases[4 * i + 1]), lo(cases[4 * i + 2]), hi(cases[4 * i + 3]);
            const float tmin = cases[4 * i].w, tmax = cases[4 * i + 1].w;
            const glm::vec3 inv = ray_inverse_direction(d);
            float enter = 0.0f;
            const bool cpu_hit = intersect_ray_box(o, inv, lo, hi, tmin, tmax, enter);
            const float g = gpu[i].x;
            const bool gpu_hit = g <= tmax;
            hits += cpu_hit;
            if (cpu_hit != gpu_hit) {
                const float exit = box_exit(o, inv, lo, hi, tmax);
                if (std::abs(enter - exit) <= 1e-6f * std::max(1.0f, std::abs(enter))) {
                    ++ambiguous;
                    continue;
                }
                bad.add() << "case " << i << ": cpu " << (cpu_hit ? "hit" : "miss") << " enter " << enter << " exit "
                          << exit << ", gpu " << g << "; o (" << o.x << ", " << o.y << ", " << o.z << ") d (" << d.x
                          << ", " << d.y << ", " << d.z << ")";
            } else if (cpu_hit && std::abs(g - enter) > 1e-5 * std::abs(enter)) {
                bad.add() << "case " << i << ": cpu enter " << enter << ", gpu " << g;
            }
        }
        EXPECT_EQ(bad.count(), 0u) << bad.report();
        EXPECT_GT(hits, kCases / 4);
        EXPECT_LT(hits, 3 * kCases / 4);
        EXPECT_LT(ambiguous, 10u);
    }
    EXPECT_GT(parallel_cases, kCases / 4);
}

// ---------------------------------------------------------------------------------------------- 3: BVH

struct TraceResult {
    bool hit = false;
    float t = 0.0f;
    uint32_t prim = 0;
    glm::vec2 uv{0.0f};
    bool runaway = false;  // the watchdog in test_bvh.comp cut the traversal loop
};

// Traces rays ((origin, tmin), (direction, tmax) pairs) through bvh.glsl over `bvh` built from `tris`,
// uploaded as the renderer does (engine/render/gpu_scene.cpp: one vec4 per vertex).
std::vector<TraceResult> gpu_trace(const Bvh& bvh, std::span<const glm::vec3> tris, const std::vector<glm::vec4>& rays,
                                   bool any_hit) {
    std::vector<glm::vec4> pos;
    for (const glm::vec3& p : tris) pos.emplace_back(p, 0.0f);
    // Two zeroed nodes of padding: a broken traversal that walks off the end reads defined data (and trips
    // the watchdog) instead of reading out of bounds.
    std::vector<gpu::GpuBvhNode> nodes = bvh.nodes;
    nodes.resize(nodes.size() + 2, gpu::GpuBvhNode{glm::vec4(0.0f), glm::vec4(0.0f)});
    vk::Buffer nb = gpu_array(nodes), pb = gpu_array(bvh.prims), tb = gpu_array(pos), rb = gpu_array(rays);
    const uint32_t count = uint32_t(rays.size() / 2);
    vk::Buffer out = gpu_output<glm::vec4>(2 * count);
    if (!run_shader("test_bvh.comp", {count, uint32_t(bvh.nodes.size()), any_hit ? 1u : 0u}, nb, pb, tb, rb, out))
        return {};
    const std::vector<glm::vec4> raw = read_back<glm::vec4>(out, 2 * count);
    std::vector<TraceResult> r(count);
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec4 a = raw[2 * i], b = raw[2 * i + 1];
        r[i] = {a.x >= rays[2 * i].w, a.x, std::bit_cast<uint32_t>(a.y), glm::vec2(a.z, a.w), b.x != 0.0f};
    }
    return r;
}

// Distance of barycentrics (u, v) from the triangle's edges.
double uv_edge_distance(glm::vec2 uv) { return std::min({double(uv.x), double(uv.y), 1.0 - uv.x - uv.y}); }

// Compares GPU traversal results with a CPU closest hit. A different prim is accepted only when it is a tie:
// the GPU's triangle is hit (by the CPU test) at the same t within 1e-5 relative. A hit/miss disagreement is
// accepted only for rays through an edge (the hitting side's barycentrics within 1e-5 of one), where the
// two-sided test's result depends on rounding; those must stay rare.
void compare_traces(const char* what, std::span<const glm::vec3> tris, const std::vector<glm::vec4>& rays,
                    const std::vector<TraceResult>& gpu, const std::vector<std::optional<Hit>>& cpu) {
    SCOPED_TRACE(what);
    ASSERT_EQ(gpu.size(), cpu.size());
    Mismatches bad("traversal");
    uint32_t ties = 0, edge_rays = 0, hits = 0, runaways = 0;
    for (size_t i = 0; i < gpu.size(); ++i) {
        const TraceResult& g = gpu[i];
        const std::optional<Hit>& c = cpu[i];
        if (g.runaway) {
            ++runaways;
            bad.add() << "ray " << i << ": traversal did not terminate (watchdog)";
            continue;
        }
        hits += c.has_value();
        if (g.hit != c.has_value()) {
            const double edge = g.hit ? uv_edge_distance(g.uv) : uv_edge_distance({c->u, c->v});
            if (edge < 1e-5) {
                ++edge_rays;
                continue;
            }
            bad.add() << "ray " << i << ": cpu " << (c ? "hit prim " + std::to_string(c->prim) : std::string("miss"))
                      << ", gpu " << (g.hit ? "hit prim " + std::to_string(g.prim) : std::string("miss"))
                      << " t " << g.t;
            continue;
        }
        if (!g.hit) continue;
        if (rel_err(g.t, c->t) > 1e-5) {
            bad.add() << "ray " << i << ": cpu t " << c->t << " (prim " << c->prim << "), gpu t " << g.t << " (prim "
                      << g.prim << ")";
            continue;
        }
        if (g.prim != c->prim) {
            const glm::vec3 o(rays[2 * i]), d(rays[2 * i + 1]);
            float t = 0.0f, u = 0.0f, v = 0.0f;
            const bool valid = g.prim < tris.size() / 3 &&
                               intersect_ray_triangle(o, d, tris[3 * g.prim], tris[3 * g.prim + 1],
                                                      tris[3 * g.prim + 2], rays[2 * i].w, FLT_MAX, t, u, v) &&
                               rel_err(t, c->t) <= 1e-5;
            if (valid) {
                ++ties;
            } else {
                bad.add() << "ray " << i << ": cpu prim " << c->prim << " at t " << c->t << ", gpu prim " << g.prim
                          << " at t " << g.t << " is not an equally close hit";
            }
        }
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
    EXPECT_EQ(runaways, 0u);
    EXPECT_LT(edge_rays, gpu.size() / 200 + 1);
    EXPECT_LT(ties, gpu.size() / 100 + 1);
    if (!tris.empty()) {
        EXPECT_GT(hits, gpu.size() / 4) << "the rays should mostly hit the scene";
    }
}

std::vector<glm::vec3> sphere_triangles() {
    const Mesh m = make_sphere(1.0f, 24);
    std::vector<glm::vec3> tris;
    for (uint32_t i : m.indices) tris.push_back(m.positions[i]);
    return tris;
}

// Rays for a scene inside [-1, 1]^3: origins in [-span, span]^3 aimed at random points of the unit cube (so
// that most rays pass through the scene), 10% exactly axis-aligned (directions with +-0 components take the
// parallel-slab path of the box test), 20% with a finite tmax.
std::vector<glm::vec4> scene_rays(Rng& rng, uint32_t count, float span) {
    std::vector<glm::vec4> rays;
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec3 o = rng.vec3(-span, span);
        glm::vec3 d = rng.vec3(-1, 1) - o;
        if (rng.chance(0.1)) {
            const int axis = rng.integer(0, 2);
            d = glm::vec3(0.0f);
            d[axis] = rng.chance(0.5) ? 1.0f : -1.0f;
        }
        if (glm::dot(d, d) == 0.0f) d = glm::vec3(0, 0, 1);
        const float tmax = rng.chance(0.2) ? rng.uniform(0.3f, 3.0f) : 1e30f;
        rays.push_back(v4(o, 0.0f));
        rays.push_back(v4(d, tmax));
    }
    return rays;
}

std::vector<std::optional<Hit>> cpu_trace(const Bvh* bvh, std::span<const glm::vec3> tris,
                                          const std::vector<glm::vec4>& rays) {
    std::vector<std::optional<Hit>> r;
    for (size_t i = 0; i < rays.size(); i += 2) {
        const glm::vec3 o(rays[i]), d(rays[i + 1]);
        r.push_back(bvh ? bvh_closest_hit(*bvh, tris, o, d, rays[i].w, rays[i + 1].w)
                        : brute_force_closest_hit(tris, o, d, rays[i].w, rays[i + 1].w));
    }
    return r;
}

// bvh_trace over a 5,000-triangle soup and the sphere from make_sphere, 10,000 rays each, against
// bvh_closest_hit and brute_force_closest_hit (see compare_traces for what counts as agreement); any-hit
// rays must hit exactly when a closest hit exists. The empty BVH must miss every ray.
TEST_F(ShaderBvh, TraversalMatchesCpu) {
    constexpr uint32_t kRays = 10000;
    Rng rng(3);
    std::vector<glm::vec3> soup;
    for (int i = 0; i < 5000; ++i) {
        const glm::vec3 c = rng.vec3(-1, 1);
        for (int k = 0; k < 3; ++k) soup.push_back(c + rng.vec3(-0.06f, 0.06f));
    }
    const std::vector<glm::vec3> sphere = sphere_triangles();
    struct Scene {
        const char* name;
        const std::vector<glm::vec3>* tris;
        float span;
    };
    for (const Scene& s : {Scene{"soup", &soup, 2.0f}, Scene{"sphere", &sphere, 2.5f}}) {
        const Bvh bvh = build_bvh(*s.tris);
        const std::vector<glm::vec4> rays = scene_rays(rng, kRays, s.span);
        const std::vector<TraceResult> gpu = gpu_trace(bvh, *s.tris, rays, false);
        ASSERT_EQ(gpu.size(), kRays);
        const std::vector<std::optional<Hit>> ref_bvh = cpu_trace(&bvh, *s.tris, rays);
        compare_traces((std::string(s.name) + " vs bvh_closest_hit").c_str(), *s.tris, rays, gpu, ref_bvh);
        // Brute force on a subset: 10,000 x 5,000 triangle tests would dominate the test's run time.
        const size_t n_brute = s.tris->size() > 3000 ? 2000 : kRays;
        const std::vector<glm::vec4> some(rays.begin(), rays.begin() + 2 * n_brute);
        compare_traces((std::string(s.name) + " vs brute force").c_str(), *s.tris, some,
                       std::vector<TraceResult>(gpu.begin(), gpu.begin() + n_brute), cpu_trace(nullptr, *s.tris, some));

        const std::vector<TraceResult> any = gpu_trace(bvh, *s.tris, rays, true);
        ASSERT_EQ(any.size(), kRays);
        Mismatches bad("any-hit");
        for (uint32_t i = 0; i < kRays; ++i) {
            if (any[i].runaway) {
                bad.add() << "ray " << i << ": any-hit traversal did not terminate";
            } else if (any[i].hit != gpu[i].hit) {
                bad.add() << "ray " << i << ": any-hit " << any[i].hit << ", closest hit " << gpu[i].hit;
            } else if (any[i].hit && (any[i].t < gpu[i].t * (1.0f - 1e-5f) || any[i].t > rays[2 * i + 1].w)) {
                bad.add() << "ray " << i << ": any-hit t " << any[i].t << " outside [closest " << gpu[i].t << ", tmax]";
            }
        }
        EXPECT_EQ(bad.count(), 0u) << s.name << ": " << bad.report();
    }

    // Empty scene: a root with count 0, left_or_first 0 and an inverted box (bvh.h).
    const std::vector<glm::vec3> none;
    const Bvh empty = build_bvh(none);
    const std::vector<glm::vec4> rays = scene_rays(rng, 1000, 3.0f);
    const std::vector<TraceResult> gpu = gpu_trace(empty, none, rays, false);
    ASSERT_EQ(gpu.size(), 1000u);
    uint32_t hits = 0, runaways = 0;
    for (const TraceResult& r : gpu) {
        hits += r.hit;
        runaways += r.runaway;
    }
    EXPECT_EQ(hits, 0u) << "the empty BVH must miss every ray";
    EXPECT_EQ(runaways, 0u) << "bvh_trace does not terminate on the empty BVH (it descends into the root as if it "
                               "were an interior node with children 0 and 1)";
}

// -------------------------------------------------------------------------------------- 4-6: shadows

// The projection of ff_shared.h's GpuLight contract, re-derived in double from the struct's fields.
glm::dvec4 project_reference(const gpu::GpuLight& L, glm::dvec3 p) {
    const glm::dvec3 rel = p - glm::dvec3(L.origin);
    const double x = glm::dot(rel, glm::dvec3(L.axis_x)), y = glm::dot(rel, glm::dvec3(L.axis_y)),
                 z = glm::dot(rel, glm::dvec3(L.direction));
    double u = x * L.axis_x.w, v = y * L.axis_y.w;
    if (uint32_t(L.origin.w) == FF_LIGHT_SPOT) {
        u /= z;
        v /= z;
    }
    return {u, v, (z - L.depth.x) / (L.depth.y - L.depth.x), z};
}

// A random point on the surface of the box.
glm::vec3 point_on_bounds(Rng& rng, const Bounds& b) {
    glm::vec3 p = b.lo + glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)) * b.extent();
    const int axis = rng.integer(0, 2);
    p[axis] = rng.chance(0.5) ? b.lo[axis] : b.hi[axis];
    return p;
}

// light_project for two directional lights (one straight down, which takes make_light's other basis helper)
// and a spot light, all from make_light: matches the contract's formula within 1e-5 (relative to max(1, |x|));
// every point on the scene bounds maps inside [-1, 1]^2 with depth in [0, 1] (for the spot light the setup
// puts the bounds inside the cone); points on the spot cone's edge map to radius 1 / (1 + 2 / res), the
// one-texel margin make_light documents.
TEST_F(ShaderShadow, Projection) {
    constexpr uint32_t kRes = 256;
    Bounds bounds;
    bounds.grow(glm::vec3(-1.5f, -0.5f, -1.0f));
    bounds.grow(glm::vec3(2.0f, 1.5f, 0.5f));
    LightDesc sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    LightDesc down;
    down.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    LightDesc spot;
    spot.type = LightType::spot;
    spot.position = glm::vec3(0.5f, 7.0f, 1.0f);
    spot.direction = glm::normalize(bounds.center() - spot.position);
    spot.cone_deg = 30.0f;
    const std::vector<LightDesc> descs = {sun, down, spot};
    std::vector<gpu::GpuLight> lights;
    for (const LightDesc& d : descs) lights.push_back(make_light(d, bounds, kRes, 0));

    // The contract's frame: orthonormal axes, the light's own direction (and position for the spot).
    for (size_t li = 0; li < lights.size(); ++li) {
        const gpu::GpuLight& L = lights[li];
        const glm::vec3 x(L.axis_x), y(L.axis_y), z(L.direction);
        EXPECT_NEAR(glm::dot(x, x), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(y, y), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(x, y), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(x, z), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(y, z), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::length(z - glm::normalize(descs[li].direction)), 0.0f, 1e-6f);
        EXPECT_EQ(L.shadow.y, kRes);
    }
    EXPECT_EQ(glm::vec3(lights[2].origin), spot.position);
    const double cos_cone = std::cos(glm::radians(double(spot.cone_deg)));

    // Cases: (point, light index) with a tag of what to check.
    enum Kind { on_bounds, anywhere, cone_edge };
    std::vector<glm::vec4> cases;
    std::vector<Kind> kinds;
    Rng rng(4);
    for (uint32_t li = 0; li < 3; ++li) {
        for (int c = 0; c < 8; ++c) {
            cases.push_back(v4(bounds.corner(c), float(li)));
            kinds.push_back(on_bounds);
        }
        for (int i = 0; i < 500; ++i) {
            cases.push_back(v4(point_on_bounds(rng, bounds), float(li)));
            kinds.push_back(on_bounds);
            cases.push_back(v4(rng.vec3(-4, 4), float(li)));
            kinds.push_back(anywhere);
        }
    }
    // Spot cone edge, with a basis around the axis built here rather than taken from the light.
    {
        const glm::dvec3 a = glm::normalize(glm::dvec3(spot.direction));
        const glm::dvec3 b1 = glm::normalize(glm::cross(a, glm::dvec3(0.3, 0.5, 0.81)));
        const glm::dvec3 b2 = glm::cross(a, b1);
        const double cone = glm::radians(double(spot.cone_deg));
        for (int i = 0; i < 64; ++i) {
            const double beta = 2.0 * kPi * i / 64.0, r = 2.0 + 5.0 * i / 64.0;
            const glm::dvec3 p = glm::dvec3(spot.position) +
                                 r * (std::cos(cone) * a +
                                      std::sin(cone) * (std::cos(beta) * b1 + std::sin(beta) * b2));
            cases.push_back(v4(glm::vec3(p), 2.0f));
            kinds.push_back(cone_edge);
        }
    }
    for (size_t i = 0; i < cases.size(); ++i) {
        if (kinds[i] == on_bounds && cases[i].w == 2.0f) {
            const glm::dvec3 to_p = glm::normalize(glm::dvec3(cases[i]) - glm::dvec3(spot.position));
            ASSERT_GE(glm::dot(to_p, glm::dvec3(spot.direction)), cos_cone) << "test setup: bounds outside the cone";
        }
    }

    const uint32_t n = uint32_t(cases.size());
    vk::Buffer lb = gpu_array(lights), map = gpu_output<float>(1), in = gpu_array(cases),
               out = gpu_output<glm::vec4>(n);
    ASSERT_TRUE(run_shader("test_shadow.comp", {n, 0}, lb, map, in, out));
    const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, n);
    Mismatches bad("projection");
    const double edge_radius = 1.0 / (1.0 + 2.0 / kRes);
    for (uint32_t i = 0; i < n; ++i) {
        const gpu::GpuLight& L = lights[uint32_t(cases[i].w)];
        const glm::dvec4 ref = project_reference(L, glm::dvec3(cases[i]));
        const glm::dvec4 g(gpu[i]);
        const bool spot_light = uint32_t(L.origin.w) == FF_LIGHT_SPOT;
        if (!(spot_light && ref.w < 0.1)) {  // the spot projection is singular at the light's plane
            for (int c = 0; c < 4; ++c)
                if (std::abs(g[c] - ref[c]) > 1e-5 * std::max(1.0, std::abs(ref[c])))
                    bad.add() << "case " << i << " component " << c << ": gpu " << g[c] << ", reference " << ref[c];
        }
        if (kinds[i] == on_bounds &&
            !(std::abs(g.x) <= 1.0 && std::abs(g.y) <= 1.0 && g.z >= 0.0 && g.z <= 1.0))
            bad.add() << "case " << i << " (light " << cases[i].w << "): bounds point maps to (" << g.x << ", " << g.y
                      << ") depth " << g.z << ", outside the map";
        if (kinds[i] == cone_edge && std::abs(std::hypot(g.x, g.y) - edge_radius) > 1e-5)
            bad.add() << "case " << i << ": cone edge at radius " << std::hypot(g.x, g.y) << ", expected "
                      << edge_radius;
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
}

// pcf_weights_1d / pcf_weight for k in {1, 3, 5, 7} at random x (and at integer and half-integer x, where
// f is 0 or the kernel is centred): first = floor(x - k/2) exactly, f = x - k/2 - first within 1e-6,
// weights (1 - f), 1, ..., 1, f within 1e-6 and their sum / k = 1 within 1e-6.
TEST_F(ShaderShadow, PcfWeights) {
    Rng rng(5);
    std::vector<glm::vec4> cases;
    for (uint32_t k : {1u, 3u, 5u, 7u}) {
        for (int i = 0; i < 500; ++i) cases.push_back({rng.uniform(-10.0f, 300.0f), float(k), 0, 0});
        for (int i = -4; i < 20; ++i) cases.push_back({0.5f * float(i), float(k), 0, 0});
    }
    const uint32_t n = uint32_t(cases.size());
    vk::Buffer lights = gpu_output<gpu::GpuLight>(1), map = gpu_output<float>(1), in = gpu_array(cases),
               out = gpu_output<glm::vec4>(3 * n);
    ASSERT_TRUE(run_shader("test_shadow.comp", {n, 1}, lights, map, in, out));
    const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, 3 * n);
    Mismatches bad("PCF weight");
    for (uint32_t i = 0; i < n; ++i) {
        const double x = cases[i].x;
        const uint32_t k = uint32_t(cases[i].y);
        const double start = x - 0.5 * k;
        const double first = std::floor(start), f = start - first;
        const glm::vec4 head = gpu[3 * i];
        const float w[8] = {gpu[3 * i + 1].x, gpu[3 * i + 1].y, gpu[3 * i + 1].z, gpu[3 * i + 1].w,
                            gpu[3 * i + 2].x, gpu[3 * i + 2].y, gpu[3 * i + 2].z, gpu[3 * i + 2].w};
        if (head.x != first || std::abs(head.y - f) > 1e-6 || std::abs(head.z - 1.0) > 1e-6)
            bad.add() << "x " << x << " k " << k << ": gpu first " << head.x << " f " << head.y << " sum/k " << head.z
                      << ", expected first " << first << " f " << f;
        double sum = 0.0;
        for (uint32_t j = 0; j <= k; ++j) {
            const double expected = j == 0 ? 1.0 - f : (j == k ? f : 1.0);
            sum += w[j];
            if (std::abs(w[j] - expected) > 1e-6)
                bad.add() << "x " << x << " k " << k << ": weight " << j << " is " << w[j] << ", expected " << expected;
        }
        if (std::abs(sum / k - 1.0) > 1e-6) bad.add() << "x " << x << " k " << k << ": weights sum to " << sum;
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
}

// The deep opacity maps' logarithm and exponential (shadow.glsl) against the C library's: -ln(x)
// within 1e-4 on [1e-4, 1] and exactly 0 at 1; exp(-y) within a relative 1.2e-4 on [0, 80], exactly 1
// at 0, in [0, 1], and neither increasing where its argument grows (the transmittance a lookup
// reads must fall with depth). Across octave boundaries too: x and y sampled densely and at powers
// of two.
TEST_F(ShaderShadow, FastLogAndExp) {
    std::vector<glm::vec4> cases;
    for (int i = 0; i <= 20000; ++i) {
        const float t = float(i) / 20000.0f;
        cases.push_back({std::pow(10.0f, -4.0f * t), 80.0f * t * t, 0, 0});
    }
    for (int e = 0; e <= 13; ++e) {
        const float x = std::ldexp(1.0f, -e);
        cases.push_back({x, float(e) * 0.6931472f, 0, 0});
        cases.push_back({std::nextafter(x, 0.0f), std::nextafter(float(e) * 0.6931472f, 100.0f), 0, 0});
    }
    const uint32_t n = uint32_t(cases.size());
    vk::Buffer lights = gpu_output<gpu::GpuLight>(1), map = gpu_output<float>(1), in = gpu_array(cases),
               out = gpu_output<glm::vec4>(n);
    ASSERT_TRUE(run_shader("test_shadow.comp", {n, 3}, lights, map, in, out));
    const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, n);
    Mismatches bad("fast log/exp");
    for (uint32_t i = 0; i < n; ++i) {
        const double x = cases[i].x, y = cases[i].y;
        if (std::abs(gpu[i].x + std::log(x)) > 1e-4)
            bad.add() << "-ln(" << x << "): gpu " << gpu[i].x << ", expected " << -std::log(x);
        const double e = std::exp(-y);
        if (std::abs(gpu[i].y - e) > 1.2e-4 * e || gpu[i].y < 0.0f || gpu[i].y > 1.0f)
            bad.add() << "exp(-" << y << "): gpu " << gpu[i].y << ", expected " << e;
    }
    if (gpu[0].x != 0.0f || gpu[0].y != 1.0f)
        bad.add() << "-ln(1) = " << gpu[0].x << " and exp(-0) = " << gpu[0].y << ", expected exactly 0 and 1";
    for (uint32_t i = 1; i <= 20000; ++i)  // the dense cases: y increasing
        if (gpu[i].y > gpu[i - 1].y) bad.add() << "exp(-y) rises from y " << cases[i - 1].y << " to " << cases[i].y;
    EXPECT_EQ(bad.count(), 0u) << bad.report();
}

// The deep opacity lookup's own-strand geometry (shadow.glsl, dom_self_sigma) against exact clipping in double
// precision: texel_below, the area of a texel on one side of a line, against the half-plane's polygon clipped to
// the texel (shoelace), within 1e-5, for random directions (and the axis-aligned and diagonal ones, where the
// trapezoid's pieces degenerate) and offsets across the whole texel and beyond; texel_line_length, a segment's
// length inside the texel, against Liang-Barsky clipping within 1e-5 of the segment's length (segments through,
// into, out of, beside and along the edges of the texel, and of zero length). Texels are half open, [lo, lo + 1),
// as the walk's floor() makes them: a line along a texel's upper edge lies in the texel above.
double half_plane_area(double nx, double ny, double c, double lx, double ly) {
    std::vector<std::array<double, 2>> poly = {{lx, ly}, {lx + 1, ly}, {lx + 1, ly + 1}, {lx, ly + 1}}, out;
    auto f = [&](const std::array<double, 2>& p) { return nx * p[0] + ny * p[1] - c; };
    for (size_t i = 0; i < poly.size(); ++i) {
        const auto &p = poly[i], &q = poly[(i + 1) % poly.size()];
        const double fp = f(p), fq = f(q);
        if (fp <= 0) out.push_back(p);
        if ((fp < 0) != (fq < 0) && fp != fq) {
            const double t = fp / (fp - fq);
            out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        }
    }
    double area = 0;
    for (size_t i = 0; i < out.size(); ++i) {
        const auto &p = out[i], &q = out[(i + 1) % out.size()];
        area += p[0] * q[1] - q[0] * p[1];
    }
    return std::abs(area) / 2;
}

double clipped_length(double ax, double ay, double bx, double by) {
    double t0 = 0, t1 = 1;
    const double d[2] = {bx - ax, by - ay}, a[2] = {ax, ay};
    for (int k = 0; k < 2; ++k) {
        if (d[k] == 0) {
            if (a[k] < 0 || a[k] >= 1) return 0;  // a line along an edge belongs to the texel above it, as in the walk
            continue;
        }
        double s0 = (0 - a[k]) / d[k], s1 = (1 - a[k]) / d[k];
        if (s0 > s1) std::swap(s0, s1);
        t0 = std::max(t0, s0);
        t1 = std::min(t1, s1);
    }
    return std::max(t1 - t0, 0.0) * std::hypot(d[0], d[1]);
}

TEST_F(ShaderShadow, OwnStrandTexelGeometry) {
    Rng rng(11);
    std::vector<glm::vec4> below, lines;
    const float pi = 3.14159265f;
    for (int i = 0; i < 4000; ++i) {
        const float angle = i < 400 ? float(i % 8) * 0.25f * pi : rng.uniform(0.0f, 2.0f * pi);
        const glm::vec2 lo(std::floor(rng.uniform(-5.0f, 5.0f)), std::floor(rng.uniform(-5.0f, 5.0f)));
        const glm::vec2 n(std::cos(angle), std::sin(angle));
        const float centre = glm::dot(n, lo + 0.5f);
        below.push_back({angle, centre + rng.uniform(-1.0f, 1.0f), lo.x, lo.y});
    }
    for (int i = 0; i < 4000; ++i) {
        glm::vec2 a(rng.uniform(-1.5f, 2.5f), rng.uniform(-1.5f, 2.5f)), b(rng.uniform(-1.5f, 2.5f), rng.uniform(-1.5f, 2.5f));
        if (i % 10 == 0) b.y = a.y;                    // horizontal
        if (i % 10 == 1) b.x = a.x;                    // vertical
        if (i % 10 == 2) a.y = b.y = float(i % 3) * 0.5f;  // along an edge or through the middle
        if (i % 10 == 3) b = a;                        // zero length
        lines.push_back({a.x, a.y, b.x, b.y});
    }
    vk::Buffer lights = gpu_output<gpu::GpuLight>(1), map = gpu_output<float>(1);
    vk::Buffer in_b = gpu_array(below), out_b = gpu_output<glm::vec4>(below.size());
    vk::Buffer in_l = gpu_array(lines), out_l = gpu_output<glm::vec4>(lines.size());
    ASSERT_TRUE(run_shader("test_shadow.comp", {uint32_t(below.size()), 4}, lights, map, in_b, out_b));
    ASSERT_TRUE(run_shader("test_shadow.comp", {uint32_t(lines.size()), 5}, lights, map, in_l, out_l));
    const std::vector<glm::vec4> gb = read_back<glm::vec4>(out_b, below.size()), gl = read_back<glm::vec4>(out_l, lines.size());
    Mismatches bad("own-strand texel geometry");
    for (size_t i = 0; i < below.size(); ++i) {
        const glm::vec4 c = below[i];
        const double expected = half_plane_area(std::cos(double(c.x)), std::sin(double(c.x)), c.y, c.z, c.w);
        if (std::abs(gb[i].x - expected) > 1e-5)
            bad.add() << "texel_below angle " << c.x << " c " << c.y << " texel (" << c.z << ", " << c.w << "): gpu "
                      << gb[i].x << ", exact " << expected;
    }
    for (size_t i = 0; i < lines.size(); ++i) {
        const glm::vec4 c = lines[i];
        const double expected = clipped_length(c.x, c.y, c.z, c.w);
        if (std::abs(gl[i].x - expected) > 1e-5 * std::max(1.0, double(std::hypot(c.z - c.x, c.w - c.y))))
            bad.add() << "texel_line_length (" << c.x << ", " << c.y << ") -> (" << c.z << ", " << c.w << "): gpu "
                      << gl[i].x << ", exact " << expected;
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
}

// A light whose map coordinates are trivial: u = x, v = y, normalized depth = z, map `res` x `res` stored
// after one unused map (so the shadow.x offset is exercised).
gpu::GpuLight unit_light(uint32_t res) {
    gpu::GpuLight L{};
    L.origin = glm::vec4(0.0f, 0.0f, 0.0f, float(FF_LIGHT_DIRECTIONAL));
    L.direction = glm::vec4(0.0f, 0.0f, 1.0f, -1.0f);
    L.axis_x = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
    L.axis_y = glm::vec4(0.0f, 1.0f, 0.0f, 1.0f);
    L.depth = glm::vec4(0.0f, 1.0f, 2.0f / float(res), 0.0f);
    L.shadow = glm::uvec4(res * res, res, 0, 0);
    L.hair_map = glm::vec4(0.0f, 0.0f, 1.0f, 1.0f);
    L.shadow.w = res;
    return L;
}

// World point of continuous texel coordinate (tx, ty) of unit_light, at normalized depth z.
glm::vec4 texel_point(float tx, float ty, uint32_t res, float z, float bias = 0.0f) {
    return {2.0f * tx / float(res) - 1.0f, 2.0f * ty / float(res) - 1.0f, z, bias};
}

// shadow_pcf against an occluder edge. Map: lit texels hold depth 1.0 (nothing in front), shadowed ones 0.0;
// points at depth 0.5. A vertical edge on the texel boundary x = 16: at distance d texels on the lit side the
// lit fraction is clamp(0.5 + d / k, 0, 1) within 1e-4. A 45-degree staircase edge (texel (i, j) lit iff
// i + j < 32) is point-antisymmetric about every point of the line x + y = 32.5 with x a multiple of 0.5, and
// the PCF kernel is even, so there the result is 0.5 (within 1e-6). Points outside the map or in front of
// the near plane are unshadowed.
TEST_F(ShaderShadow, PcfStraightEdge) {
    constexpr uint32_t kRes = 32;
    const gpu::GpuLight L = unit_light(kRes);
    vk::Buffer lb = gpu_array(std::vector<gpu::GpuLight>{L});
    auto make_map = [&](auto lit) {
        std::vector<float> map(2 * kRes * kRes, 0.0f);  // the first map is unused: all occluded
        for (uint32_t j = 0; j < kRes; ++j)
            for (uint32_t i = 0; i < kRes; ++i) map[kRes * kRes + j * kRes + i] = lit(i, j) ? 1.0f : 0.0f;
        return gpu_array(map);
    };
    vk::Buffer vertical = make_map([](uint32_t i, uint32_t) { return i < 16; });
    vk::Buffer diagonal = make_map([](uint32_t i, uint32_t j) { return i + j < 32; });

    for (uint32_t k : {1u, 3u, 5u, 7u}) {
        SCOPED_TRACE("k = " + std::to_string(k));
        std::vector<glm::vec4> cases;
        std::vector<double> expected;
        const float reach = 0.5f * float(k) + 1.0f;
        for (float d = -reach; d <= reach; d += 0.125f) {
            cases.push_back(texel_point(16.0f - d, 13.3f, kRes, 0.5f));
            expected.push_back(std::clamp(0.5 + d / k, 0.0, 1.0));
        }
        Rng rng(6 + k);
        for (int i = 0; i < 64; ++i) {
            const float d = rng.uniform(-reach, reach);
            cases.push_back(texel_point(16.0f - d, rng.uniform(8.0f, 24.0f), kRes, 0.5f));
            expected.push_back(std::clamp(0.5 + double(d) / k, 0.0, 1.0));
        }
        // Outside the map, and in front of the near plane: unshadowed whatever the map says.
        cases.push_back(texel_point(40.0f, 16.0f, kRes, 0.5f));
        expected.push_back(1.0);
        cases.push_back(texel_point(20.0f, 16.0f, kRes, -0.25f));
        expected.push_back(1.0);
        const uint32_t n = uint32_t(cases.size());
        vk::Buffer in = gpu_array(cases), out = gpu_output<glm::vec4>(n);
        ASSERT_TRUE(run_shader("test_shadow.comp", {n, 2, k}, lb, vertical, in, out));
        const std::vector<glm::vec4> gpu = read_back<glm::vec4>(out, n);
        Mismatches bad("straight edge");
        for (uint32_t i = 0; i < n; ++i) {
            if (std::abs(gpu[i].x - expected[i]) > 1e-4)
                bad.add() << "texel x " << (cases[i].x + 1.0f) * 0.5f * kRes << ": lit " << gpu[i].x << ", expected "
                          << expected[i];
        }
        EXPECT_EQ(bad.count(), 0u) << bad.report();

        std::vector<glm::vec4> diag;
        for (float x = 10.0f; x <= 22.0f; x += 0.5f) diag.push_back(texel_point(x, 32.5f - x, kRes, 0.5f));
        const uint32_t nd = uint32_t(diag.size());
        vk::Buffer din = gpu_array(diag), dout = gpu_output<glm::vec4>(nd);
        ASSERT_TRUE(run_shader("test_shadow.comp", {nd, 2, k}, lb, diagonal, din, dout));
        const std::vector<glm::vec4> dg = read_back<glm::vec4>(dout, nd);
        for (uint32_t i = 0; i < nd; ++i)
            EXPECT_NEAR(dg[i].x, 0.5, 1e-6) << "45-degree edge at texel (" << (diag[i].x + 1.0f) * 16.0f << ", "
                                            << (diag[i].y + 1.0f) * 16.0f << ")";
    }
}

// ------------------------------------------------------------------------------------------ 7: shading

struct ShadingCase {
    glm::vec3 t, l, e, kd, ks;
    float n, psi;
};

std::vector<glm::vec3> gpu_kajiya_kay(const std::vector<ShadingCase>& cases) {
    std::vector<glm::vec4> in;
    for (const ShadingCase& c : cases) in.insert(in.end(), {v4(c.t), v4(c.l), v4(c.e), v4(c.kd, c.n), v4(c.ks, c.psi)});
    const uint32_t n = uint32_t(cases.size());
    vk::Buffer ib = gpu_array(in), out = gpu_output<glm::vec4>(n);
    if (!run_shader("test_shading.comp", {n}, ib, out)) return {};
    std::vector<glm::vec3> r;
    for (const glm::vec4& v : read_back<glm::vec4>(out, n)) r.emplace_back(v);
    return r;
}

glm::dvec3 reference(const ShadingCase& c) {
    return kajiya_kay_reference(c.t, c.l, c.e, c.kd, c.ks, c.n, c.psi);
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// kajiya_kay against shading_reference.h: 4,096 random cases (uniform unit t, l, e; Kd, Ks in [0, 1]^3;
// n in [1, 100]; psi in [-0.2, 0.2]) within 1e-4 relative (plus 1e-6 absolute, for values that are 0 up to
// float rounding); then analytic cases: Ks = 0 gives Kd sin(theta); the specular is 1 on the shifted mirror
// cone theta + phi = pi + psi and smaller beside it; t == l, t == -e, t == -l and over-long unit vectors are
// finite (acos of a clamped cosine) and equal the reference.
TEST_F(ShaderShading, KajiyaKayMatchesReference) {
    Rng rng(7);
    std::vector<ShadingCase> cases;
    for (int i = 0; i < 4096; ++i)
        cases.push_back({rng.unit(), rng.unit(), rng.unit(), rng.vec3(0, 1), rng.vec3(0, 1), rng.uniform(1.0f, 100.0f),
                         rng.uniform(-0.2f, 0.2f)});
    const std::vector<glm::vec3> gpu = gpu_kajiya_kay(cases);
    ASSERT_EQ(gpu.size(), cases.size());
    Mismatches bad("shading");
    for (size_t i = 0; i < cases.size(); ++i) {
        const glm::dvec3 ref = reference(cases[i]);
        for (int c = 0; c < 3; ++c)
            if (!(std::abs(gpu[i][c] - ref[c]) <= 1e-4 * std::abs(ref[c]) + 1e-6))
                bad.add() << "case " << i << " channel " << c << ": gpu " << gpu[i][c] << ", reference " << ref[c]
                          << " (n " << cases[i].n << ")";
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();

    // Analytic cases. Tangent along z; directions at polar angle a and azimuth b around it.
    auto at = [](double a, double b) {
        return glm::vec3(glm::dvec3(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a)));
    };
    const glm::vec3 tz(0, 0, 1);
    std::vector<ShadingCase> diffuse, peak, beside, grazing;
    const glm::vec3 kd(0.2f, 0.5f, 0.9f);
    for (int i = 0; i <= 16; ++i)
        diffuse.push_back({tz, at(kPi * i / 16, 0.3 * i), rng.unit(), kd, glm::vec3(0), 20, 0.1f});
    for (float n : {1.0f, 10.0f, 100.0f})
        for (float psi : {0.0f, 0.1f, -0.15f})
            for (double theta : {0.4, 1.0, 1.6, 2.5}) {
                const double phi = kPi + psi - theta;  // in [0, pi] for these thetas
                peak.push_back({tz, at(theta, 0.7), at(phi, 2.9), glm::vec3(0), glm::vec3(1), n, psi});
                beside.push_back({tz, at(theta, 0.7), at(phi + 0.05, 2.9), glm::vec3(0), glm::vec3(1), n, psi});
                beside.push_back({tz, at(theta, 0.7), at(phi - 0.05, 2.9), glm::vec3(0), glm::vec3(1), n, psi});
            }
    for (int i = 0; i < 16; ++i) {
        const glm::vec3 t = rng.unit(), longer = t * (1.0f + 3e-7f);  // |dot| slightly above 1 before the clamp
        const float psi = i % 2 ? 0.0f : rng.uniform(-0.2f, 0.2f);
        grazing.push_back({t, t, -t, kd, glm::vec3(1), 10, psi});
        grazing.push_back({longer, longer, -longer, kd, glm::vec3(1), 10, psi});
        grazing.push_back({t, -t, t, kd, glm::vec3(1), 10, psi});
        grazing.push_back({t, t, t, kd, glm::vec3(1), 1, psi});
        grazing.push_back({t, rng.unit(), -t, kd, glm::vec3(1), 50, psi});
    }
    const std::vector<glm::vec3> gd = gpu_kajiya_kay(diffuse), gp = gpu_kajiya_kay(peak), gb = gpu_kajiya_kay(beside),
                                 gg = gpu_kajiya_kay(grazing);
    ASSERT_EQ(gd.size(), diffuse.size());
    for (size_t i = 0; i < diffuse.size(); ++i) {
        const double s = std::sin(kPi * i / 16);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(gd[i][c], kd[c] * s, 1e-5) << "diffuse at theta = pi * " << i << " / 16";
    }
    for (size_t i = 0; i < peak.size(); ++i) {
        EXPECT_NEAR(gp[i].x, 1.0, 1e-4) << "specular peak, n " << peak[i].n << " psi " << peak[i].psi;
        EXPECT_LT(gb[2 * i].x, gp[i].x - 1e-4) << "beside the peak, n " << peak[i].n << " psi " << peak[i].psi;
        EXPECT_LT(gb[2 * i + 1].x, gp[i].x - 1e-4) << "beside the peak, n " << peak[i].n << " psi " << peak[i].psi;
    }
    for (size_t i = 0; i < grazing.size(); ++i) {
        ASSERT_TRUE(finite(gg[i])) << "grazing case " << i;
        const glm::dvec3 ref = reference(grazing[i]);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(gg[i][c], ref[c], 1e-4 * std::abs(ref[c]) + 1e-3) << "grazing " << i;
    }
    // t == l and t == -e is on the unshifted mirror cone: pure specular 1.
    EXPECT_NEAR(gg[5].x, 1.0, 1e-4);
}

// ------------------------------------------------------------------------------------------ 8: coverage

using Polygon = std::vector<glm::dvec2>;

// Sutherland-Hodgman step: keeps the part of the polygon with sign * (p[axis] - bound) <= 0. Clipping a
// polygon against a convex region this way keeps its signed (winding-weighted) area, whatever its shape.
Polygon clip_half_plane(const Polygon& in, int axis, double bound, double sign) {
    Polygon out;
    for (size_t i = 0; i < in.size(); ++i) {
        const glm::dvec2 a = in[i], b = in[(i + 1) % in.size()];
        const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
        if (da <= 0.0) out.push_back(a);
        if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

double shoelace(const Polygon& p) {
    double a = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::dvec2 u = p[i], v = p[(i + 1) % p.size()];
        a += u.x * v.y - v.x * u.y;
    }
    return 0.5 * a;
}

// |area| of the polygon inside the pixel square [px, px + 1] x [py, py + 1].
double clipped_area(Polygon p, glm::dvec2 pixel) {
    p = clip_half_plane(p, 0, pixel.x, -1.0);
    p = clip_half_plane(p, 0, pixel.x + 1.0, 1.0);
    p = clip_half_plane(p, 1, pixel.y, -1.0);
    p = clip_half_plane(p, 1, pixel.y + 1.0, 1.0);
    return p.size() < 3 ? 0.0 : std::abs(shoelace(p));
}

// A footprint as the test shader exchanges it (6 vec4, layout in test_coverage.comp).
struct FootprintRecord {
    std::array<glm::vec4, 6> v{};
    glm::vec2 q(int i) const { return i % 2 ? glm::vec2(v[i / 2].z, v[i / 2].w) : glm::vec2(v[i / 2].x, v[i / 2].y); }
    // Cap arcs: c0 = entries 4, 5, 6 and c1 = entries 7, 8, 9 of the vec2 sequence.
    glm::vec2 arc(int cap, int j) const { return q(4 + 3 * cap + j); }
    bool cap(int c) const { return v[5][c] != 0.0f; }
    glm::vec2 pixel() const { return {v[5].z, v[5].w}; }
    float coverage() const { return v[5].z; }  // results only: the coverage replaces the pixel
    std::array<Polygon, 3> polygons() const {
        auto d = [&](int i) { return glm::dvec2(q(i)); };
        auto a = [&](int c, int j) { return glm::dvec2(arc(c, j)); };
        Polygon quad{d(0), d(1), d(2), d(3)};
        // Each cap is closed along the quad edge it stands on (coverage.glsl): q1 .. c1 .. q2, q3 .. c0 .. q0.
        Polygon tip = cap(1) ? Polygon{d(1), a(1, 0), a(1, 1), a(1, 2), d(2)} : Polygon{};
        Polygon root = cap(0) ? Polygon{d(3), a(0, 0), a(0, 1), a(0, 2), d(0)} : Polygon{};
        return {quad, tip, root};
    }
    void set(int i, glm::vec2 p) {
        v[i / 2][2 * (i % 2)] = p.x;
        v[i / 2][2 * (i % 2) + 1] = p.y;
    }
};

// The exact coverage footprint_coverage computes: the polygons' areas inside the pixel, summed, at most 1.
double coverage_reference(const FootprintRecord& f, glm::dvec2 pixel) {
    double a = 0.0;
    for (const Polygon& p : f.polygons())
        if (!p.empty()) a += clipped_area(p, pixel);
    return std::min(a, 1.0);
}

// Runs footprint_coverage (mode 0: explicit footprints; mode 1: segment_footprint from segment records) and
// returns the footprints as the shader built them, with the coverage in place of the pixel.
std::vector<FootprintRecord> gpu_coverage(const std::vector<FootprintRecord>& cases, uint32_t mode) {
    std::vector<glm::vec4> in;
    for (const FootprintRecord& r : cases) in.insert(in.end(), r.v.begin(), r.v.end());
    const uint32_t n = uint32_t(cases.size());
    vk::Buffer ib = gpu_array(in), out = gpu_output<glm::vec4>(6 * size_t(n));
    if (!run_shader("test_coverage.comp", {n, mode}, ib, out)) return {};
    const std::vector<glm::vec4> raw = read_back<glm::vec4>(out, 6 * size_t(n));
    std::vector<FootprintRecord> r(n);
    for (uint32_t i = 0; i < n; ++i) std::copy_n(raw.begin() + 6 * i, 6, r[i].v.begin());
    return r;
}

// A segment_footprint call (mode 1 record): s0 -> s1, joint normals and half lengths, half widths, caps.
struct Segment {
    glm::vec2 s0, s1, n0, n1;
    float m0, m1, h0, h1, cap0 = 0.0f, cap1 = 0.0f;
    FootprintRecord at(glm::vec2 pixel) const {
        FootprintRecord r;
        // The pixel is repeated where explicit records keep it (mode 1 does not read v[5]).
        r.v = {v4(s0, s1), v4(n0, n1), glm::vec4(m0, m1, h0, h1), glm::vec4(cap0, cap1, pixel.x, pixel.y),
               glm::vec4(0), glm::vec4(0, 0, pixel.x, pixel.y)};
        return r;
    }
    // The same footprint traversed the other way round (quad and caps): the segment reversed with the joint
    // normals kept, so that they point to the new segment's right.
    Segment reversed() const { return {s1, s0, n1, n0, m1, m0, h1, h0, cap1, cap0}; }
    // A straight segment of width 2h: butt joints, perpendicular normals.
    static Segment straight(glm::vec2 s0, glm::vec2 s1, float h, float cap0 = 0.0f, float cap1 = 0.0f) {
        const glm::vec2 d = s1 - s0;
        const glm::vec2 a = glm::dot(d, d) > 0.0f ? glm::normalize(d) : glm::vec2(1, 0), n(-a.y, a.x);
        return {s0, s1, n, n, h, h, h, h, cap0, cap1};
    }
    // Pixels whose squares may meet the footprint (a conservative box around ends, joints and caps).
    std::vector<glm::vec2> pixels() const {
        const float r = std::max({m0, m1, h0, h1, cap0, cap1}) * 1.2f + 1.0f;
        const glm::vec2 lo = glm::floor(glm::min(s0, s1) - r), hi = glm::floor(glm::max(s0, s1) + r);
        std::vector<glm::vec2> p;
        for (float y = lo.y; y <= hi.y; y += 1.0f)
            for (float x = lo.x; x <= hi.x; x += 1.0f) p.emplace_back(x, y);
        return p;
    }
};

// Every GPU coverage against coverage_reference of the footprint the GPU reports, within 1e-5 absolute.
void expect_matches_reference(const char* what, const std::vector<FootprintRecord>& cases,
                              const std::vector<FootprintRecord>& gpu) {
    ASSERT_EQ(gpu.size(), cases.size()) << what;
    Mismatches bad(what);
    for (size_t i = 0; i < gpu.size(); ++i) {
        const glm::dvec2 pixel = cases[i].pixel();
        const double ref = coverage_reference(gpu[i], pixel);
        if (!(std::abs(gpu[i].coverage() - ref) <= 1e-5))
            bad.add() << "case " << i << " pixel (" << pixel.x << ", " << pixel.y << "): gpu " << gpu[i].coverage()
                      << ", reference " << ref << "; quad (" << gpu[i].q(0).x << ", " << gpu[i].q(0).y << ") ("
                      << gpu[i].q(1).x << ", " << gpu[i].q(1).y << ") (" << gpu[i].q(2).x << ", " << gpu[i].q(2).y
                      << ") (" << gpu[i].q(3).x << ", " << gpu[i].q(3).y << ")";
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
}

// Cap `cap` (0: root, 1: tip) of a footprint record: the half-polygon arc (at 45, 90 and 135 degrees) bulging
// out of the quad edge from -> to, away from `centre`, by a random 0.1-1 of the edge's half length.
void set_cap_arc(FootprintRecord& r, Rng& rng, int cap, glm::vec2 from, glm::vec2 to, glm::vec2 centre) {
    const glm::vec2 mid = 0.5f * (from + to), half = 0.5f * (to - from);
    glm::vec2 out(-half.y, half.x);
    if (glm::dot(out, mid - centre) < 0.0f) out = -out;
    out *= rng.uniform(0.1f, 1.0f);
    for (int j = 0; j < 3; ++j) {
        const float a = float(kPi) * 0.25f * float(j + 1);
        r.set(4 + 3 * cap + j, mid - half * std::cos(a) + out * std::sin(a));
    }
}

// A convex quad around `centre` (counter-clockwise, or clockwise if `cw`), with half-elliptic 5-gon caps
// bulging out of edges q1 q2 and q3 q0 when asked for.
FootprintRecord random_footprint(Rng& rng, glm::vec2 centre, bool cw, bool cap0, bool cap1) {
    std::array<float, 4> ang;
    for (float& a : ang) a = rng.uniform(0.0f, 2.0f * float(kPi));
    std::sort(ang.begin(), ang.end());
    FootprintRecord r;
    std::array<glm::vec2, 4> q;
    for (int i = 0; i < 4; ++i) {
        const float rad = rng.uniform(0.05f, 1.5f);
        q[size_t(i)] = centre + rad * glm::vec2(std::cos(ang[size_t(i)]), std::sin(ang[size_t(i)]));
    }
    if (cw) std::reverse(q.begin(), q.end());
    for (int i = 0; i < 4; ++i) r.set(i, q[size_t(i)]);
    if (cap0) set_cap_arc(r, rng, 0, q[3], q[0], centre);
    if (cap1) set_cap_arc(r, rng, 1, q[1], q[2], centre);
    r.v[5].x = cap0 ? 1.0f : 0.0f;
    r.v[5].y = cap1 ? 1.0f : 0.0f;
    return r;
}

// footprint_coverage against the clipping reference for 10,000 random convex quads of both orientations,
// half with caps, at screen positions up to +-1000 px (so the pixel-relative arithmetic is exercised), for
// pixels around and inside them; and for random segment_footprint footprints (mitred joint normals,
// caps) over every pixel of their bounds.
TEST_F(ShaderCoverage, MatchesClipping) {
    Rng rng(8);
    std::vector<FootprintRecord> cases;
    for (int i = 0; i < 10000; ++i) {
        const glm::vec2 shift(float(rng.integer(-1000, 1000)), float(rng.integer(-1000, 1000)));
        FootprintRecord r = random_footprint(rng, shift + glm::vec2(rng.uniform(-1, 2), rng.uniform(-1, 2)),
                                             rng.chance(0.5), rng.chance(0.5), rng.chance(0.5));
        r.v[5].z = shift.x + float(rng.integer(-1, 1));
        r.v[5].w = shift.y + float(rng.integer(-1, 1));
        cases.push_back(r);
    }
    expect_matches_reference("explicit footprint", cases, gpu_coverage(cases, 0));

    std::vector<FootprintRecord> seg_cases;
    for (int i = 0; i < 150; ++i) {
        const glm::vec2 s0 = glm::vec2(float(rng.integer(-1000, 1000)), float(rng.integer(-1000, 1000))) +
                             glm::vec2(rng.uniform(0, 1), rng.uniform(0, 1));
        const float ang = rng.uniform(0.0f, 2.0f * float(kPi)), len = rng.uniform(0.0f, 6.0f);
        const glm::vec2 a(std::cos(ang), std::sin(ang)), s1 = s0 + len * a;
        Segment s = Segment::straight(s0, s1, rng.uniform(0.01f, 3.0f));
        s.h1 = rng.uniform(0.01f, 3.0f);
        // Mitred joints: the joint normal turned by up to 0.6 rad, its half length h / cos(turn).
        const float t0 = rng.uniform(-0.6f, 0.6f), t1 = rng.uniform(-0.6f, 0.6f);
        const glm::vec2 perp(-a.y, a.x);
        s.n0 = std::cos(t0) * perp + std::sin(t0) * a;
        s.n1 = std::cos(t1) * perp + std::sin(t1) * a;
        s.m0 = s.h0 / std::cos(t0);
        s.m1 = s.h1 / std::cos(t1);
        if (rng.chance(0.5)) s.cap0 = s.h0 * rng.uniform(0.0f, 1.0f);
        if (rng.chance(0.5)) s.cap1 = s.h1 * rng.uniform(0.0f, 1.0f);
        for (glm::vec2 p : s.pixels()) seg_cases.push_back(s.at(p));
    }
    expect_matches_reference("segment footprint", seg_cases, gpu_coverage(seg_cases, 1));
}

// floor_int is floor() for |v| <= 2^22 and clamps beyond (the footprint bounds of a segment near the camera
// plane reach 1e7 px), negative values and exact integers included; span_bits sets bit i of a sample row
// exactly when its sample x = (i + 0.5) / 8 lies in [xl, xr], ends included, for spans inside, across and
// outside the pixel and ends exactly on samples.
TEST_F(ShaderCoverage, IntegerHelpers) {
    Rng rng(12);
    std::vector<FootprintRecord> cases;
    auto value = [&](int i) -> float {
        switch (i % 5) {
            case 0: return rng.uniform(-2000.0f, 2000.0f);
            case 1: return float(rng.integer(-5000, 5000));                                  // exact integers
            case 2: return std::nextafter(float(rng.integer(-5000, 5000)), -1e9f);            // just below one
            case 3: return rng.uniform(-2e7f, 2e7f);                                        // clamped
            default: return rng.uniform(-1.0f, 1.0f) * 4194304.0f;                          // up to 2^22
        }
    };
    auto span_end = [&](int i) -> float {
        switch (i % 3) {
            case 0: return rng.uniform(-0.5f, 1.5f);
            case 1: return (float(rng.integer(-2, 9)) + 0.5f) / 8.0f;  // exactly on a sample
            default: return rng.uniform(-1e6f, 1e6f);
        }
    };
    for (int i = 0; i < 6000; ++i) {
        FootprintRecord r;
        r.v[0] = glm::vec4(value(i), value(i + 1 + rng.integer(0, 3)), span_end(i), span_end(i + rng.integer(0, 2)));
        cases.push_back(r);
    }
    const std::vector<FootprintRecord> gpu = gpu_coverage(cases, 3);
    ASSERT_EQ(gpu.size(), cases.size());
    Mismatches bad_floor("floor_int"), bad_span("span_bits");
    for (size_t i = 0; i < cases.size(); ++i) {
        const glm::vec4 c = cases[i].v[0], g = gpu[i].v[0];
        for (int k = 0; k < 2; ++k) {
            const double want = std::clamp(std::floor(double(c[k])), -4194304.0, 4194304.0);
            if (double(g[k]) != want) bad_floor.add() << "floor_int(" << c[k] << ") = " << g[k] << ", want " << want;
        }
        uint32_t want = 0;
        for (int s = 0; s < 8; ++s) {
            const float x = (float(s) + 0.5f) / 8.0f;
            if (c.z <= x && x <= c.w) want |= 1u << s;
        }
        if (uint32_t(g.z) != want)
            bad_span.add() << "span_bits(" << c.z << ", " << c.w << ") = " << uint32_t(g.z) << ", want " << want;
    }
    EXPECT_EQ(bad_floor.count(), 0u) << bad_floor.report();
    EXPECT_EQ(bad_span.count(), 0u) << bad_span.report();
}

// Which of a pixel's 8 x 8 samples lie in a convex polygon, exactly (in double), for the vertices as the
// shader received them. A sample within 1e-4 px of an edge's line is ambiguous (float rounding decides it) and
// left out of the comparison (bit set in `unsure`).
void sample_mask_reference(const Polygon& poly, glm::dvec2 pixel, uint64_t& inside, uint64_t& unsure) {
    inside = unsure = 0;
    const double o = shoelace(poly) >= 0.0 ? 1.0 : -1.0;
    for (int j = 0; j < 8; ++j) {
        for (int i = 0; i < 8; ++i) {
            const glm::dvec2 s = pixel + glm::dvec2((i + 0.5) / 8.0, (j + 0.5) / 8.0);
            bool in = true, near = false;
            for (size_t k = 0; k < poly.size(); ++k) {
                const glm::dvec2 a = poly[k], d = poly[(k + 1) % poly.size()] - a;
                const double len = glm::length(d);
                if (len == 0.0) continue;
                const double dist = o * (d.x * (s.y - a.y) - d.y * (s.x - a.x)) / len;
                if (std::abs(dist) < 1e-4) near = true;
                else if (dist < 0.0) in = false;
            }
            const uint64_t bit = uint64_t(1) << (8 * j + i);
            if (!in) continue;  // outside some edge by more than the tolerance
            if (near) unsure |= bit; else inside |= bit;
        }
    }
}

// quad_mask and pentagon_mask (coverage_mask.glsl) against exact point-in-polygon tests: 6000 random convex
// quads of both orientations (points of ellipses from 0.005 to 3 px across, strand-like slivers among them)
// with caps on two opposite edges, at screen positions up to +-1000 px; and axis-aligned rectangles whose
// edges lie on sample rows and columns, on pixel borders and exactly horizontal or vertical (where the
// shader's horizontal-edge rule decides). Every sample farther than 1e-4 px from an edge must agree.
TEST_F(ShaderCoverage, SampleMasks) {
    Rng rng(21);
    std::vector<FootprintRecord> cases;
    for (int i = 0; i < 6000; ++i) {
        const glm::vec2 pixel(float(rng.integer(-1000, 1000)), float(rng.integer(-1000, 1000)));
        std::array<glm::vec2, 4> q;
        if (i % 4 == 3) {
            // Axis-aligned: ends on sample centres (k + 0.5) / 8, pixel borders, or anywhere.
            auto coord = [&]() {
                switch (rng.integer(0, 2)) {
                    case 0: return (float(rng.integer(-2, 9)) + 0.5f) / 8.0f;
                    case 1: return float(rng.integer(0, 1));
                    default: return rng.uniform(-0.5f, 1.5f);
                }
            };
            float x0 = coord(), x1 = coord(), y0 = coord(), y1 = coord();
            if (x0 > x1) std::swap(x0, x1);
            if (y0 > y1) std::swap(y0, y1);
            q = {pixel + glm::vec2(x0, y0), pixel + glm::vec2(x1, y0), pixel + glm::vec2(x1, y1),
                 pixel + glm::vec2(x0, y1)};
        } else {
            const glm::vec2 centre = pixel + glm::vec2(rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f));
            const float rx = rng.uniform(0.0025f, 1.5f), ry = i % 4 == 0 ? rng.uniform(0.01f, 0.2f) : rng.uniform(0.0025f, 1.5f);
            const float rot = rng.uniform(0.0f, 2.0f * float(kPi));
            std::array<float, 4> ang;
            for (float& a : ang) a = rng.uniform(0.0f, 2.0f * float(kPi));
            std::sort(ang.begin(), ang.end());
            for (size_t k = 0; k < 4; ++k) {
                const glm::vec2 e(rx * std::cos(ang[k]), ry * std::sin(ang[k]));
                q[k] = centre + glm::vec2(e.x * std::cos(rot) - e.y * std::sin(rot), e.x * std::sin(rot) + e.y * std::cos(rot));
            }
        }
        if (rng.chance(0.5)) std::reverse(q.begin(), q.end());
        FootprintRecord r;
        for (int k = 0; k < 4; ++k) r.set(k, q[size_t(k)]);
        // Caps: half-polygons bulging out of edges q3 q0 (root) and q1 q2 (tip), as coverage.glsl builds them.
        const glm::vec2 centre = 0.25f * (q[0] + q[1] + q[2] + q[3]);
        set_cap_arc(r, rng, 0, q[3], q[0], centre);
        set_cap_arc(r, rng, 1, q[1], q[2], centre);
        r.v[5] = glm::vec4(1.0f, 1.0f, pixel.x, pixel.y);
        cases.push_back(r);
    }
    std::vector<glm::vec4> in;
    for (const FootprintRecord& r : cases) in.insert(in.end(), r.v.begin(), r.v.end());
    const uint32_t n = uint32_t(cases.size());
    vk::Buffer ib = gpu_array(in), out = gpu_output<glm::vec4>(6 * size_t(n));
    ASSERT_TRUE(run_shader("test_coverage.comp", {n, 4u}, ib, out));
    const std::vector<glm::vec4> raw = read_back<glm::vec4>(out, 6 * size_t(n));
    Mismatches bad("sample mask");
    uint64_t compared = 0, covered = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const std::array<Polygon, 3> polys = cases[i].polygons();  // quad, tip, root
        const glm::dvec2 pixel = cases[i].pixel();
        const char* names[3] = {"quad", "tip cap", "root cap"};
        const int slot[3] = {0, 2, 1};  // results: quad, root cap, tip cap
        for (int k = 0; k < 3; ++k) {
            const glm::vec4 g = raw[6 * i + uint32_t(slot[k])];
            uint64_t got = 0;
            for (int h = 0; h < 4; ++h) got |= uint64_t(uint32_t(g[h])) << (16 * h);
            uint64_t want, unsure;
            sample_mask_reference(polys[size_t(k)], pixel, want, unsure);
            compared += 64 - uint64_t(std::popcount(unsure));
            covered += uint64_t(std::popcount(want));
            if ((got & ~unsure) != want)
                bad.add() << "case " << i << " " << names[k] << ": got " << std::hex << got << ", want " << want
                          << " (unsure " << unsure << ")" << std::dec;
        }
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
    EXPECT_GT(covered, compared / 20) << "the cases must cover samples, not only miss them";
}

// The signed integral of clamp(x, 0, 1) dy over the part of the edge a -> b with 0 <= y <= 1, exactly (in
// double): clamp(x(y), 0, 1) is linear between the y where x crosses 0 and 1, so the trapezoid rule is exact
// on each piece.
double edge_integral_reference(glm::dvec2 a, glm::dvec2 b) {
    if (a.y == b.y) return 0.0;
    const double sign = b.y > a.y ? 1.0 : -1.0;
    if (b.y < a.y) std::swap(a, b);
    const double y0 = std::clamp(a.y, 0.0, 1.0), y1 = std::clamp(b.y, 0.0, 1.0);
    if (y1 <= y0) return 0.0;
    auto x_at = [&](double y) { return a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y); };
    std::vector<double> ys{y0, y1};
    if (b.x != a.x)
        for (double xc : {0.0, 1.0}) {
            const double y = a.y + (xc - a.x) * (b.y - a.y) / (b.x - a.x);
            if (y > y0 && y < y1) ys.push_back(y);
        }
    std::sort(ys.begin(), ys.end());
    double sum = 0.0;
    for (size_t i = 0; i + 1 < ys.size(); ++i)
        sum += 0.5 * (ys[i + 1] - ys[i]) *
               (std::clamp(x_at(ys[i]), 0.0, 1.0) + std::clamp(x_at(ys[i + 1]), 0.0, 1.0));
    return sign * sum;
}

// edge_integral against the exact integral within 1e-5, and its orientation: reversing an edge negates it
// (within 1e-6). Edges: random, horizontal, vertical, entirely left / right of the pixel, and nearly
// vertical (|dx / dy| from 1e-7 to 1e-2 — a hanging strand's long edges on screen).
TEST_F(ShaderCoverage, EdgeIntegral) {
    Rng rng(9);
    std::vector<FootprintRecord> cases;
    auto add = [&](glm::vec2 a, glm::vec2 b) {
        FootprintRecord r;
        r.v[0] = v4(a, b);
        cases.push_back(r);
    };
    for (int i = 0; i < 4000; ++i) {
        const glm::vec2 a(rng.uniform(-1.5f, 2.5f), rng.uniform(-1.5f, 2.5f));
        switch (i % 6) {
            case 0: add(a, {rng.uniform(-1.5f, 2.5f), rng.uniform(-1.5f, 2.5f)}); break;
            case 1: add(a, {rng.uniform(-1.5f, 2.5f), a.y}); break;                        // horizontal
            case 2: add(a, {a.x, rng.uniform(-1.5f, 2.5f)}); break;                        // vertical
            case 3: add({-a.x - 1.6f, a.y}, {rng.uniform(-3.0f, -0.01f), rng.uniform(-1.5f, 2.5f)}); break;  // left
            case 4: add({a.x + 2.6f, a.y}, {rng.uniform(1.01f, 3.0f), rng.uniform(-1.5f, 2.5f)}); break;    // right
            default: {
                const float dy = rng.uniform(0.5f, 3.0f) * (rng.chance(0.5) ? 1.0f : -1.0f);
                const float slope = std::pow(10.0f, rng.uniform(-7.0f, -2.0f)) * (rng.chance(0.5) ? 1.0f : -1.0f);
                const glm::vec2 s(rng.uniform(0.0f, 1.0f), rng.uniform(-1.0f, 0.5f));
                add(s, s + glm::vec2(slope * dy, dy));
            }
        }
    }
    const std::vector<FootprintRecord> gpu = gpu_coverage(cases, 2);
    ASSERT_EQ(gpu.size(), cases.size());
    Mismatches bad("edge integral"), sign("orientation");
    for (size_t i = 0; i < cases.size(); ++i) {
        const glm::vec2 a(cases[i].v[0].x, cases[i].v[0].y), b(cases[i].v[0].z, cases[i].v[0].w);
        const double ref = edge_integral_reference(a, b);
        const float fwd = gpu[i].v[0].x, back = gpu[i].v[0].y;
        if (!(std::abs(fwd - ref) <= 1e-5))
            bad.add() << "edge (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << "): gpu " << fwd
                      << ", exact " << ref;
        if (!(std::abs(fwd + back) <= 1e-6))
            sign.add() << "edge (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << "): " << fwd
                       << " forward, " << back << " backward";
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
    EXPECT_EQ(sign.count(), 0u) << sign.report();
}

// The same footprint traversed the other way round: quad q1 q0 q3 q2, and each cap moved to the other quad
// edge slot with its arc reversed, so that both cap polygons are reversed too (q0 c0[2] c0[1] c0[0] q3 and
// q2 c1[2] c1[1] c1[0] q1). segment_footprint always builds one orientation (normals on the segment's
// left), so the other one can only be made explicitly.
FootprintRecord reversed_footprint(const FootprintRecord& f, glm::vec2 pixel) {
    FootprintRecord r;
    for (int i = 0; i < 4; ++i) r.set(i, f.q(i ^ 1));
    for (int j = 0; j < 3; ++j) {
        r.set(4 + j, f.arc(1, 2 - j));
        r.set(7 + j, f.arc(0, 2 - j));
    }
    r.v[5] = glm::vec4(f.v[5].y, f.v[5].x, pixel.x, pixel.y);
    return r;
}

// Coverage does not depend on orientation: random segment footprints (with caps) as segment_footprint builds
// them, and random explicit quads with caps, cover every pixel equally (within 1e-5) when traversed the
// other way round, which is also checked against the clipping reference.
TEST_F(ShaderCoverage, Orientation) {
    Rng rng(10);
    std::vector<FootprintRecord> segs;
    for (int i = 0; i < 100; ++i) {
        const glm::vec2 s0(rng.uniform(10, 20), rng.uniform(10, 20));
        const glm::vec2 s1 = s0 + glm::vec2(rng.uniform(-6, 6), rng.uniform(-6, 6));
        const float h = rng.uniform(0.05f, 3.0f);
        const Segment s = Segment::straight(s0, s1, h, rng.chance(0.7) ? h * rng.uniform(0, 1) : 0.0f,
                                            rng.chance(0.7) ? h * rng.uniform(0, 1) : 0.0f);
        for (glm::vec2 p : s.pixels()) segs.push_back(s.at(p));
    }
    std::vector<FootprintRecord> fwd = gpu_coverage(segs, 1);
    ASSERT_EQ(fwd.size(), segs.size());
    for (int i = 0; i < 4000; ++i) {
        FootprintRecord r = random_footprint(rng, {rng.uniform(-1, 2), rng.uniform(-1, 2)}, rng.chance(0.5),
                                             rng.chance(0.5), rng.chance(0.5));
        r.v[5].z = float(rng.integer(-1, 1));
        r.v[5].w = float(rng.integer(-1, 1));
        segs.push_back(r);
    }
    const std::vector<FootprintRecord> quads(segs.begin() + fwd.size(), segs.end()),
        gq = gpu_coverage(quads, 0);
    ASSERT_EQ(gq.size(), quads.size());
    fwd.insert(fwd.end(), gq.begin(), gq.end());
    std::vector<FootprintRecord> rev;
    for (size_t i = 0; i < fwd.size(); ++i) rev.push_back(reversed_footprint(fwd[i], segs[i].pixel()));
    const std::vector<FootprintRecord> gr = gpu_coverage(rev, 0);
    ASSERT_EQ(gr.size(), rev.size());
    Mismatches bad("orientation");
    double total = 0.0;
    for (size_t i = 0; i < fwd.size(); ++i) {
        total += fwd[i].coverage();
        if (!(std::abs(fwd[i].coverage() - gr[i].coverage()) <= 1e-5))
            bad.add() << "case " << i << (i < fwd.size() - quads.size() ? " (segment)" : " (quad)") << ": "
                      << fwd[i].coverage() << " one way, " << gr[i].coverage() << " the other";
    }
    EXPECT_EQ(bad.count(), 0u) << bad.report();
    EXPECT_GT(total, 100.0) << "the cases should cover something";
    expect_matches_reference("reversed", rev, gr);
}

// Summed over the pixel grid, a straight ribbon without caps covers exactly its area, for widths 0.01 to 8 px
// at 0, 30, 45 and 80 degrees. The sum equals the area of the quad segment_footprint built within 1e-4
// relative (edge_integral evaluates each edge from its first vertex, up to 25 px away, so each pixel carries
// ~1e-6 px^2 of rounding: 3e-5 relative summed for the 0.01 px ribbon). That area is w x L within 1e-4
// relative plus what rounding the four float vertices may change (2 L ulp(largest coordinate): 9e-5 px^2
// here, 4e-4 relative for the 0.01 px ribbon). Each pixel also matches the reference.
TEST_F(ShaderCoverage, RibbonArea) {
    constexpr float kLength = 24.0f;
    const glm::vec2 s0(1.37f, 0.21f);
    std::vector<FootprintRecord> cases;
    struct Config {
        float width, degrees;
        size_t first, count;
    };
    std::vector<Config> configs;
    for (float w : {0.01f, 0.1f, 0.5f, 1.0f, 2.5f, 8.0f})
        for (float deg : {0.0f, 30.0f, 45.0f, 80.0f}) {
            const double rad = glm::radians(double(deg));
            const glm::vec2 s1 = s0 + kLength * glm::vec2(std::cos(rad), std::sin(rad));
            const Segment s = Segment::straight(s0, s1, 0.5f * w);
            const std::vector<glm::vec2> px = s.pixels();
            configs.push_back({w, deg, cases.size(), px.size()});
            for (glm::vec2 p : px) cases.push_back(s.at(p));
        }
    const std::vector<FootprintRecord> gpu = gpu_coverage(cases, 1);
    ASSERT_EQ(gpu.size(), cases.size());
    for (const Config& c : configs) {
        double sum = 0.0;
        for (size_t i = c.first; i < c.first + c.count; ++i) sum += gpu[i].coverage();
        const Polygon quad = gpu[c.first].polygons()[0];
        const double area = std::abs(shoelace(quad)), wl = double(c.width) * kLength;
        float largest = 0.0f;
        for (const glm::dvec2& p : quad) largest = std::max({largest, float(std::abs(p.x)), float(std::abs(p.y))});
        const double rounding = 2.0 * kLength * (std::nextafter(largest, FLT_MAX) - largest);
        EXPECT_LE(rel_err(sum, area), 1e-4)
            << "width " << c.width << " at " << c.degrees << " degrees: covered " << sum << ", quad area " << area;
        EXPECT_NEAR(area, wl, 1e-4 * wl + rounding) << "width " << c.width << " at " << c.degrees << " degrees";
    }
    expect_matches_reference("ribbon", cases, gpu);
}

// End caps: a zero-length segment with both caps of half-along extent h is a disc of radius h, so its
// coverage sums to pi h^2 (within 0.5%: the caps are 5-gons given the half-ellipses' area); a segment of
// length L with caps of extent c (seen at an angle) sums to 2 h L + pi h c.
TEST_F(ShaderCoverage, CapDisc) {
    std::vector<FootprintRecord> cases;
    struct Config {
        float h, len, cap;
        size_t first, count;
    };
    std::vector<Config> configs;
    for (float h : {0.3f, 1.0f, 2.5f, 6.0f})
        for (auto [len, cap_factor] : {std::pair{0.0f, 1.0f}, std::pair{10.0f, 0.5f}}) {
            const glm::vec2 s0(20.3f, 17.8f), s1 = s0 + len * glm::normalize(glm::vec2(3.0f, 1.0f));
            const float cap = h * cap_factor;
            const Segment s = Segment::straight(s0, s1, h, cap, cap);
            const std::vector<glm::vec2> px = s.pixels();
            configs.push_back({h, len, cap, cases.size(), px.size()});
            for (glm::vec2 p : px) cases.push_back(s.at(p));
        }
    const std::vector<FootprintRecord> gpu = gpu_coverage(cases, 1);
    ASSERT_EQ(gpu.size(), cases.size());
    for (const Config& c : configs) {
        double sum = 0.0;
        for (size_t i = c.first; i < c.first + c.count; ++i) sum += gpu[i].coverage();
        const double expected = 2.0 * c.h * c.len + kPi * c.h * c.cap;
        EXPECT_LE(rel_err(sum, expected), 5e-3)
            << "h " << c.h << " length " << c.len << " cap " << c.cap << ": covered " << sum << ", expected "
            << expected;
    }
    expect_matches_reference("caps", cases, gpu);
}

}  // namespace
}  // namespace ff
