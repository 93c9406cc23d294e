#include "accel/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "accel/intersect.h"
#include "core/result.h"

namespace ff {
namespace {

constexpr int kBins = 16;
constexpr uint32_t kAlwaysLeaf = 4;      // ranges this small become leaves without asking the SAH
constexpr uint32_t kSahDepthLimit = 32;  // below this depth only median splits (see kBvhMaxDepth)
constexpr float kTraversalCost = 1.0f;   // one node visit, in units of one triangle test

// Why kBvhMaxDepth holds: every split leaves both sides non-empty, so depth <= 32 SAH levels; a range
// at depth 32 has fewer than 2^32 triangles and each median split halves it, so <= 29 more levels
// bring it to kBvhMaxLeafSize: 61 < 64.
static_assert(kSahDepthLimit + 29 < kBvhMaxDepth);
static_assert(kAlwaysLeaf <= kBvhMaxLeafSize);

struct Box {
    glm::vec3 lo{std::numeric_limits<float>::max()};
    glm::vec3 hi{-std::numeric_limits<float>::max()};
    void grow(glm::vec3 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void grow(const Box& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
};

// Half the surface area; only meaningful for non-empty boxes (callers check counts first).
float half_area(const Box& b) {
    glm::vec3 e = b.hi - b.lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// One triangle during the build: its box and id, 32 bytes so that partitioning moves everything a
// node pass reads together (no indirection into per-triangle arrays).
struct PrimRef {
    glm::vec3 lo;
    uint32_t id;
    glm::vec3 hi;
    float unused;
    // Binning key. Always computed by this one expression, so the binning and partition passes agree.
    glm::vec3 centroid() const { return (lo + hi) * 0.5f; }
};

// Maps a centroid coordinate to a bin; scale = kBins / extent (0 when the axis is not binned).
int bin_of(float c, float cmin, float scale) {
    float k = (c - cmin) * scale;  // >= 0 and finite because cmin is the minimum of the same values
    return std::clamp(int(k), 0, kBins - 1);
}

struct Split {
    int axis = -1;
    int bin = 0;        // left side = bins [0, bin]
    float scale = 0.0f;  // the axis' bin scale, reused by the partition so both passes bin identically
    float cost = std::numeric_limits<float>::infinity();  // sum of area * count of both sides
};

Split find_sah_split(const PrimRef* refs, size_t count, const Box& centroids) {
    struct Bin {
        Box box;
        uint32_t count = 0;
    };
    std::array<std::array<Bin, kBins>, 3> bins{};
    glm::vec3 scale(0.0f);
    const glm::vec3 extent = centroids.hi - centroids.lo;
    for (int a = 0; a < 3; ++a) {
        float s = float(kBins) / extent[a];
        scale[a] = extent[a] > 0.0f && std::isfinite(s) ? s : 0.0f;  // tiny extents would overflow
    }
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 c = refs[i].centroid();
        Box b{refs[i].lo, refs[i].hi};
        for (int a = 0; a < 3; ++a) {
            if (scale[a] == 0.0f) continue;
            Bin& bin = bins[a][size_t(bin_of(c[a], centroids.lo[a], scale[a]))];
            bin.box.grow(b);
            ++bin.count;
        }
    }
    Split best;
    for (int a = 0; a < 3; ++a) {
        if (scale[a] == 0.0f) continue;
        // right[i] = area * count of bins [i, kBins); the left side is accumulated in the second sweep.
        std::array<float, kBins> right_cost{};
        Box acc;
        uint32_t n = 0;
        for (int i = kBins - 1; i > 0; --i) {
            acc.grow(bins[a][size_t(i)].box);
            n += bins[a][size_t(i)].count;
            right_cost[size_t(i)] = n > 0 ? half_area(acc) * float(n) : -1.0f;
        }
        acc = Box{};
        n = 0;
        for (int i = 0; i + 1 < kBins; ++i) {
            acc.grow(bins[a][size_t(i)].box);
            n += bins[a][size_t(i)].count;
            if (n == 0 || right_cost[size_t(i + 1)] < 0.0f) continue;  // one side empty: not a split
            float cost = half_area(acc) * float(n) + right_cost[size_t(i + 1)];
            if (cost < best.cost) best = {a, i, scale[a], cost};
        }
    }
    return best;
}

gpu::GpuBvhNode make_node(const Box& box, uint32_t left_or_first, uint32_t count) {
    gpu::GpuBvhNode node;
    node.lo = glm::vec4(box.lo, std::bit_cast<float>(left_or_first));
    node.hi = glm::vec4(box.hi, std::bit_cast<float>(count));
    return node;
}

}  // namespace

Bvh build_bvh(std::span<const glm::vec3> tri_vertices) {
    FF_CHECK_MSG(tri_vertices.size() % 3 == 0, "build_bvh: vertex count must be a multiple of 3");
    const size_t tri_count = tri_vertices.size() / 3;
    FF_CHECK_MSG(tri_count < std::numeric_limits<uint32_t>::max(), "build_bvh: too many triangles");

    Bvh bvh;
    if (tri_count == 0) {
        Box inverted;
        inverted.lo = glm::vec3(1e30f);
        inverted.hi = glm::vec3(-1e30f);
        bvh.nodes.push_back(make_node(inverted, 0, 0));
        return bvh;
    }

    std::vector<PrimRef> refs(tri_count);
    for (size_t t = 0; t < tri_count; ++t) {
        const glm::vec3 &a = tri_vertices[3 * t], &b = tri_vertices[3 * t + 1], &c = tri_vertices[3 * t + 2];
        for (const glm::vec3& p : {a, b, c})
            FF_CHECK_MSG(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
                         "build_bvh: non-finite vertex");
        refs[t] = {glm::min(a, glm::min(b, c)), uint32_t(t), glm::max(a, glm::max(b, c)), 0.0f};
    }

    // A binary tree with L >= 1 leaves has 2L - 1 nodes; L <= tri_count.
    bvh.nodes.reserve(2 * tri_count - 1);
    bvh.nodes.emplace_back();

    struct Task {
        uint32_t node, begin, end, depth;
    };
    std::vector<Task> stack;
    stack.push_back({0, 0, uint32_t(tri_count), 0});
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        PrimRef* first = refs.data() + task.begin;
        const uint32_t count = task.end - task.begin;

        Box box, centroids;
        for (uint32_t i = 0; i < count; ++i) {
            box.grow(Box{first[i].lo, first[i].hi});
            centroids.grow(first[i].centroid());
        }

        // Decide: leaf, SAH split, or median split (mid = first index of the right child).
        uint32_t mid = 0;
        bool leaf = count <= kAlwaysLeaf;
        if (!leaf) {
            Split split;
            if (task.depth < kSahDepthLimit) split = find_sah_split(first, count, centroids);
            if (split.axis >= 0) {
                // Costs in units of triangle tests times the node's half area (so a flat node with zero
                // area needs no division): leaf = count * A, split = C_trav * A + sum(A_side * n_side).
                const float area = half_area(box);
                leaf = count <= kBvhMaxLeafSize && float(count) * area <= kTraversalCost * area + split.cost;
                if (!leaf) {
                    const int a = split.axis;
                    PrimRef* m = std::partition(first, first + count, [&](const PrimRef& r) {
                        return bin_of(r.centroid()[a], centroids.lo[a], split.scale) <= split.bin;
                    });
                    mid = uint32_t(m - refs.data());
                }
            } else {
                // No SAH split exists (centroids coincide) or we are past the SAH depth limit.
                leaf = count <= kBvhMaxLeafSize;
            }
            // mid stays 0 unless a partition ran; a partition that left a side empty (impossible for a
            // split with both bin counts > 0, checked anyway) also falls back to the median.
            if (!leaf && (mid <= task.begin || mid >= task.end)) {
                // Median split on the widest centroid axis; with coincident centroids every order is
                // equally good and this is just the middle by index.
                const glm::vec3 e = centroids.hi - centroids.lo;
                const int a = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
                mid = task.begin + count / 2;
                if (e[a] > 0.0f)
                    std::nth_element(first, refs.data() + mid, first + count, [a](const PrimRef& l, const PrimRef& r) {
                        return l.centroid()[a] < r.centroid()[a];
                    });
            }
        }

        if (leaf) {
            bvh.nodes[task.node] = make_node(box, task.begin, count);
            continue;
        }
        const uint32_t left = uint32_t(bvh.nodes.size());
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        bvh.nodes[task.node] = make_node(box, left, 0);
        // Right pushed first so the left subtree is built (and laid out) first: depth-first node order.
        stack.push_back({left + 1, mid, task.end, task.depth + 1});
        stack.push_back({left, task.begin, mid, task.depth + 1});
    }

    bvh.prims.resize(tri_count);
    for (size_t i = 0; i < tri_count; ++i) bvh.prims[i] = refs[i].id;
    return bvh;
}

std::optional<Hit> bvh_closest_hit(const Bvh& bvh, std::span<const glm::vec3> tri_vertices, glm::vec3 origin,
                                   glm::vec3 dir, float tmin, float tmax) {
    FF_CHECK_MSG(tri_vertices.size() == 3 * bvh.prims.size(), "bvh_closest_hit: not the BVH's triangles");
    if (bvh_is_empty(bvh)) return std::nullopt;
    const glm::vec3 inv_dir = ray_inverse_direction(dir);

    Hit best{tmax, 0, 0.0f, 0.0f};
    bool found = false;
    float enter = 0.0f;
    const gpu::GpuBvhNode& root = bvh.nodes[0];
    if (!intersect_ray_box(origin, inv_dir, glm::vec3(root.lo), glm::vec3(root.hi), tmin, tmax, enter))
        return std::nullopt;

    // Entries are nodes whose box the ray entered at `enter`; they are skipped on pop once a closer
    // hit is known. At most one entry per level is pending, hence the kBvhMaxDepth bound.
    struct Entry {
        uint32_t node;
        float enter;
    };
    std::array<Entry, kBvhMaxDepth> stack;
    uint32_t sp = 0;
    uint32_t node = 0;
    for (;;) {
        const gpu::GpuBvhNode& n = bvh.nodes[node];
        const uint32_t count = bvh_count(n), first = bvh_left_or_first(n);
        bool descend = false;
        if (count > 0) {
            for (uint32_t i = first; i < first + count; ++i) {
                const uint32_t id = bvh.prims[i];
                if (intersect_ray_triangle(origin, dir, tri_vertices[3 * id], tri_vertices[3 * id + 1],
                                           tri_vertices[3 * id + 2], tmin, best.t, best.t, best.u, best.v)) {
                    best.prim = id;
                    found = true;
                }
            }
        } else {
            const gpu::GpuBvhNode &l = bvh.nodes[first], &r = bvh.nodes[first + 1];
            float tl = 0.0f, tr = 0.0f;
            const bool hit_l = intersect_ray_box(origin, inv_dir, glm::vec3(l.lo), glm::vec3(l.hi), tmin, best.t, tl);
            const bool hit_r = intersect_ray_box(origin, inv_dir, glm::vec3(r.lo), glm::vec3(r.hi), tmin, best.t, tr);
            if (hit_l && hit_r) {
                const bool left_first = tl <= tr;
                FF_CHECK(sp < kBvhMaxDepth);
                stack[sp++] = {left_first ? first + 1 : first, left_first ? tr : tl};
                node = left_first ? first : first + 1;
                descend = true;
            } else if (hit_l || hit_r) {
                node = hit_l ? first : first + 1;
                descend = true;
            }
        }
        if (descend) continue;
        // Pop the next pending node that can still hold a closer hit.
        while (sp > 0 && stack[sp - 1].enter > best.t) --sp;
        if (sp == 0) break;
        node = stack[--sp].node;
    }
    if (!found) return std::nullopt;
    return best;
}

std::optional<Hit> brute_force_closest_hit(std::span<const glm::vec3> tri_vertices, glm::vec3 origin,
                                           glm::vec3 dir, float tmin, float tmax) {
    Hit best{tmax, 0, 0.0f, 0.0f};
    bool found = false;
    for (size_t id = 0; id < tri_vertices.size() / 3; ++id) {
        if (intersect_ray_triangle(origin, dir, tri_vertices[3 * id], tri_vertices[3 * id + 1],
                                   tri_vertices[3 * id + 2], tmin, best.t, best.t, best.u, best.v)) {
            best.prim = uint32_t(id);
            found = true;
        }
    }
    if (!found) return std::nullopt;
    return best;
}

}  // namespace ff
