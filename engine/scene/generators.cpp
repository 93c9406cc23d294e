#include "scene/generators.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <vector>

namespace ff {

Pcg32::Pcg32(uint64_t seed, uint64_t stream) : inc_((stream << 1u) | 1u) {
    // The reference seeding procedure: advance once, add the seed, advance again.
    next_u32();
    state_ += seed;
    next_u32();
}

uint32_t Pcg32::next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

float Pcg32::next_float() { return float(next_u32() >> 8) * (1.0f / 16777216.0f); }

namespace {

constexpr float pi = std::numbers::pi_v<float>;

// Uniform in [0, 1) with 53 bits, for picking among many triangles by cumulative area.
double next_double(Pcg32& rng) {
    const uint64_t hi = rng.next_u32() >> 5;  // 27 bits
    const uint64_t lo = rng.next_u32() >> 6;  // 26 bits
    return double((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

std::string num(uint64_t v) { return std::to_string(v); }

// Triangles eligible for roots with a cumulative-area table; a root is drawn by a binary search on it.
struct AreaSampler {
    std::vector<uint32_t> triangles;  // triangle indices with positive area that passed the filter
    std::vector<double> cumulative;   // cumulative[i] = total area of triangles[0..i]

    double total() const { return cumulative.empty() ? 0.0 : cumulative.back(); }

    uint32_t pick(Pcg32& rng) const {
        const double x = next_double(rng) * total();
        size_t i = size_t(std::upper_bound(cumulative.begin(), cumulative.end(), x) - cumulative.begin());
        return triangles[std::min(i, triangles.size() - 1)];
    }
};

bool triangle_ok(const Mesh& m, size_t t) {
    const size_t n = m.positions.size();
    return m.indices[3 * t] < n && m.indices[3 * t + 1] < n && m.indices[3 * t + 2] < n;
}

glm::vec3 face_cross(const Mesh& m, size_t t) {
    const glm::vec3& a = m.positions[m.indices[3 * t]];
    const glm::vec3& b = m.positions[m.indices[3 * t + 1]];
    const glm::vec3& c = m.positions[m.indices[3 * t + 2]];
    return glm::cross(b - a, c - a);
}

// min_normal_y: only triangles whose geometric normal has y > min_normal_y (use -2 to accept all).
AreaSampler build_sampler(const Mesh& m, float min_normal_y) {
    AreaSampler s;
    double sum = 0.0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        if (!triangle_ok(m, t)) continue;  // out-of-range indices are skipped rather than read
        const glm::vec3 c = face_cross(m, t);
        const double area = 0.5 * double(glm::length(c));
        if (!(area > 0.0) || !std::isfinite(area)) continue;
        if (c.y / float(2.0 * area) <= min_normal_y) continue;
        sum += area;
        s.triangles.push_back(uint32_t(t));
        s.cumulative.push_back(sum);
    }
    return s;
}

struct SurfacePoint {
    glm::vec3 position;
    glm::vec3 normal;  // unit
};

// Uniform point on triangle t (fold the unit square onto the triangle) with the interpolated vertex normal,
// or the face normal where the mesh has no per-vertex normals or they cancel out.
SurfacePoint sample_triangle(const Mesh& m, uint32_t t, Pcg32& rng) {
    float u = rng.next_float();
    float v = rng.next_float();
    if (u + v > 1.0f) {
        u = 1.0f - u;
        v = 1.0f - v;
    }
    const uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
    const float w = 1.0f - u - v;
    SurfacePoint p;
    p.position = w * m.positions[i0] + u * m.positions[i1] + v * m.positions[i2];
    glm::vec3 n{0.0f};
    if (m.normals.size() == m.positions.size()) n = w * m.normals[i0] + u * m.normals[i1] + v * m.normals[i2];
    const float len = glm::length(n);
    if (!(len > 1e-6f) || !std::isfinite(len)) {
        n = face_cross(m, t);
        p.normal = glm::normalize(n);
    } else {
        p.normal = n / len;
    }
    return p;
}

// The growth frame of a strand that bends from its normal toward -Y. The bending happens in the vertical
// plane holding the normal; `horizontal` is the unit XZ direction of that plane (random when the normal is
// vertical) and `side` is perpendicular to the plane, hence to every direction the strand takes.
struct BendFrame {
    float alpha0;  // angle of the normal from +Y
    glm::vec3 horizontal;
    glm::vec3 side;

    glm::vec3 direction(float alpha) const {
        return std::sin(alpha) * horizontal + glm::vec3(0.0f, std::cos(alpha), 0.0f);
    }
};

BendFrame make_frame(const glm::vec3& n, Pcg32& rng) {
    BendFrame f;
    f.alpha0 = std::acos(std::clamp(n.y, -1.0f, 1.0f));
    const float azimuth = rng.next_range(0.0f, 2.0f * pi);  // drawn always so the stream does not depend on n
    glm::vec3 h{n.x, 0.0f, n.z};
    const float hl = glm::length(h);
    f.horizontal = hl > 1e-4f ? h / hl : glm::vec3(std::cos(azimuth), 0.0f, std::sin(azimuth));
    f.side = glm::vec3(-f.horizontal.z, 0.0f, f.horizontal.x);
    return f;
}

float smooth_ramp(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}

struct Sphere {
    glm::vec3 center;
    float radius;  // points after the root are kept at least this far from the centre
};

glm::vec3 push_outside(glm::vec3 p, const Sphere& s, const glm::vec3& fallback_dir) {
    const glm::vec3 d = p - s.center;
    const float r = glm::length(d);
    if (r >= s.radius) return p;
    return s.center + (r > 1e-12f ? d / r : fallback_dir) * s.radius;
}

// One scalp strand: segments steps of the bent centreline plus curl/wave offsets, with every point after the
// root pushed out of `sphere` (when given). Steps are applied incrementally so a pushed point carries the rest
// of the strand with it (the hair slides over the surface instead of jumping back inside).
void grow_scalp_strand(StrandSet& out, const ScalpParams& p, const SurfacePoint& root, float length, Pcg32& rng,
                       const Sphere* sphere) {
    const BendFrame frame = make_frame(root.normal, rng);
    const float curl_phase = rng.next_range(0.0f, 2.0f * pi);
    const float wave_phase = rng.next_range(0.0f, 2.0f * pi);
    const uint32_t segs = std::max(p.segments, 1u);
    const float seg_len = length / float(segs);
    const float period = p.curl_period > 1e-6f ? p.curl_period : 1e-6f;
    const float fall = std::clamp(p.fall, 0.0f, 1.0f);

    // ideal(s): the point at arc length s along the unconstrained strand; the root stays fixed.
    glm::vec3 centre = root.position;
    auto offset_at = [&](float s, const glm::vec3& dir) {
        if (p.curl == 0.0f && p.wave == 0.0f) return glm::vec3(0.0f);
        const glm::vec3 b1 = frame.side;
        const glm::vec3 b2 = glm::cross(dir, b1);
        const float ramp = smooth_ramp(s / (0.1f * length + 1e-9f));  // offsets fade in so the root stays put
        const float th = 2.0f * pi * s / period + curl_phase;
        const glm::vec3 curl = p.curl * (std::cos(th) * b1 + std::sin(th) * b2);
        const glm::vec3 wave = p.wave * std::sin(2.0f * pi * s / period + wave_phase) * b1;
        return ramp * (curl + wave);
    };

    glm::vec3 prev_ideal = root.position;
    glm::vec3 prev = root.position;
    out.points.push_back(root.position);
    for (uint32_t k = 0; k < segs; ++k) {
        const float t = (float(k) + 0.5f) / float(segs);
        // Gravity-like: the strand turns toward -Y quickly near the root and straightens out toward the tip.
        const float w = fall * (1.0f - (1.0f - t) * (1.0f - t));
        const glm::vec3 dir = frame.direction(frame.alpha0 + w * (pi - frame.alpha0));
        centre += dir * seg_len;
        const float s = float(k + 1) * seg_len;
        const glm::vec3 ideal = centre + offset_at(s, dir);
        const glm::vec3 step = ideal - prev_ideal;
        prev_ideal = ideal;
        glm::vec3 next = prev + step;
        if (sphere) {
            next = push_outside(next, *sphere, root.normal);
            // Restore the step length the push changed, then push once more (second-order length change).
            const glm::vec3 d = next - prev;
            const float dl = glm::length(d);
            if (dl > 1e-12f) next = prev + d * (glm::length(step) / dl);
            next = push_outside(next, *sphere, root.normal);
        }
        out.points.push_back(next);
        prev = next;
    }
    out.first.push_back(uint32_t(out.points.size()));
}

// The parser checks this too, naming the field; this keeps direct callers from asking for billions of points.
Result<void> check_points(uint32_t count, uint32_t segs) {
    const uint64_t points = uint64_t(count) * (uint64_t(segs) + 1);
    if (points > max_generated_points)
        return fail("count x (segments + 1) = " + num(count) + " x " + num(uint64_t(segs) + 1) + " = " + num(points) +
                    " points exceeds the limit of " + num(max_generated_points));
    return {};
}

}  // namespace

Result<StrandSet> generate_scalp(const ScalpParams& params, uint32_t seed, const Mesh* mesh) {
    StrandSet out;
    Pcg32 rng(seed, 0x5ca1bull);
    const uint32_t segs = std::max(params.segments, 1u);
    if (auto ok = check_points(params.count, segs); !ok) return std::unexpected(ok.error());
    AreaSampler sampler;
    if (mesh) {
        sampler = build_sampler(*mesh, -0.2f);
        if (sampler.total() <= 0.0) return out;
    }
    out.first.reserve(size_t(params.count) + 1);
    out.points.reserve(size_t(params.count) * (segs + 1));
    const float cos_max = std::cos(std::clamp(params.coverage_deg, 0.0f, 180.0f) * pi / 180.0f);
    const Sphere sphere{params.sphere_center, params.sphere_radius * 1.02f};
    for (uint32_t i = 0; i < params.count; ++i) {
        SurfacePoint root;
        if (mesh) {
            root = sample_triangle(*mesh, sampler.pick(rng), rng);
        } else {
            // Uniform by area on the cap: cos(theta) uniform in [cos_max, 1] (Archimedes' hat-box theorem).
            const float cos_t = 1.0f - rng.next_float() * (1.0f - cos_max);
            const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
            const float phi = rng.next_range(0.0f, 2.0f * pi);
            root.normal = {sin_t * std::cos(phi), cos_t, sin_t * std::sin(phi)};
            root.position = params.sphere_center + params.sphere_radius * root.normal;
        }
        const float length = params.length * rng.next_range(0.85f, 1.15f);
        grow_scalp_strand(out, params, root, length, rng, mesh ? nullptr : &sphere);
    }
    return out;
}

Result<StrandSet> generate_fur(const FurParams& params, uint32_t seed, const Mesh& mesh) {
    StrandSet out;
    Pcg32 rng(seed, 0xf00dull);
    if (auto ok = check_points(params.count, std::max(params.segments, 1u)); !ok) return std::unexpected(ok.error());
    const AreaSampler sampler = build_sampler(mesh, -2.0f);
    if (sampler.total() <= 0.0) return out;
    const uint32_t segs = std::max(params.segments, 1u);
    const float bend = std::clamp(params.bend, 0.0f, 1.0f);
    out.first.reserve(size_t(params.count) + 1);
    out.points.reserve(size_t(params.count) * (segs + 1));
    for (uint32_t i = 0; i < params.count; ++i) {
        const SurfacePoint root = sample_triangle(mesh, sampler.pick(rng), rng);
        const BendFrame frame = make_frame(root.normal, rng);
        const float seg_len = params.length * rng.next_range(0.9f, 1.1f) / float(segs);
        glm::vec3 p = root.position;
        out.points.push_back(p);
        for (uint32_t k = 0; k < segs; ++k) {
            // The bend grows linearly with arc length: a fur strand droops a little more at each segment.
            const float t = (float(k) + 0.5f) / float(segs);
            p += frame.direction(frame.alpha0 + bend * t * (pi - frame.alpha0)) * seg_len;
            out.points.push_back(p);
        }
        out.first.push_back(uint32_t(out.points.size()));
    }
    return out;
}

Result<StrandSet> generate_grass(const GrassParams& params, uint32_t seed) {
    StrandSet out;
    Pcg32 rng(seed, 0x6a55ull);
    const uint32_t segs = std::max(params.segments, 1u);
    if (auto ok = check_points(params.count, segs); !ok) return std::unexpected(ok.error());
    out.first.reserve(size_t(params.count) + 1);
    out.points.reserve(size_t(params.count) * (segs + 1));
    for (uint32_t i = 0; i < params.count; ++i) {
        const glm::vec3 root{params.center.x + (rng.next_float() - 0.5f) * params.size.x, params.center.y,
                             params.center.z + (rng.next_float() - 0.5f) * params.size.y};
        const float h = std::max(0.0f, params.height * (1.0f + params.height_jitter * rng.next_range(-1.0f, 1.0f)));
        const float phi = rng.next_range(0.0f, 2.0f * pi);
        const glm::vec3 lean{std::cos(phi), 0.0f, std::sin(phi)};
        const float reach = params.bend * rng.next_range(0.7f, 1.3f) * h;
        // Parabolic profile: height linear in t, horizontal displacement quadratic, so the blade leaves the
        // ground vertically and curves over toward its tip.
        for (uint32_t k = 0; k <= segs; ++k) {
            const float t = float(k) / float(segs);
            out.points.push_back(root + glm::vec3(0.0f, h * t, 0.0f) + lean * (reach * t * t));
        }
        out.first.push_back(uint32_t(out.points.size()));
    }
    return out;
}

void append(StrandSet& dst, const StrandSet& src) {
    const size_t dst_points = dst.points.size();
    const size_t src_points = src.points.size();
    // Keep an attribute when both sides have it, or when one side contributes no points (so appending into an
    // empty set copies src's attributes). Otherwise the result could not be one-per-point, so drop it.
    auto merge = [&](auto& d, const auto& s) {
        if (src_points == 0) return;
        if (dst_points == 0) {
            d = s;
            return;
        }
        if (!d.empty() && !s.empty()) d.insert(d.end(), s.begin(), s.end());
        else d.clear();
    };
    merge(dst.thickness, src.thickness);
    merge(dst.transparency, src.transparency);
    merge(dst.color, src.color);
    const uint32_t base = uint32_t(dst_points);
    dst.first.reserve(dst.first.size() + src.strand_count());
    for (size_t i = 1; i < src.first.size(); ++i) dst.first.push_back(base + src.first[i]);
    dst.points.insert(dst.points.end(), src.points.begin(), src.points.end());
}

void apply_placement(StrandSet& strands, float scale, glm::vec3 translate) {
    for (auto& p : strands.points) p = p * scale + translate;
    for (auto& t : strands.thickness) t *= std::abs(scale);
}

Result<void> validate(const StrandSet& s, const std::string& name) {
    const std::string prefix = name + ": ";
    if (s.first.empty()) return fail(prefix + "first: empty; it must hold strand_count() + 1 entries");
    if (s.first[0] != 0) return fail(prefix + "first[0]: is " + num(s.first[0]) + ", must be 0");
    for (size_t i = 1; i < s.first.size(); ++i)
        if (s.first[i] < s.first[i - 1])
            return fail(prefix + "first[" + num(i) + "]: " + num(s.first[i]) + " is less than first[" + num(i - 1) +
                        "] = " + num(s.first[i - 1]));
    const size_t n = s.points.size();
    if (s.first.back() != n)
        return fail(prefix + "first[" + num(s.first.size() - 1) + "]: " + num(s.first.back()) +
                    " does not match the point count " + num(n));
    auto check_size = [&](size_t size, const char* field) -> Result<void> {
        if (size != 0 && size != n)
            return fail(prefix + field + ": " + num(size) + " entries for " + num(n) + " points (must be 0 or " +
                        num(n) + ")");
        return {};
    };
    if (auto r = check_size(s.thickness.size(), "thickness"); !r) return r;
    if (auto r = check_size(s.transparency.size(), "transparency"); !r) return r;
    if (auto r = check_size(s.color.size(), "color"); !r) return r;
    static const char* const axis[] = {"x", "y", "z"};
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(s.points[i][c]))
                return fail(prefix + "points[" + num(i) + "]." + axis[c] + ": not a finite number");
    for (size_t i = 0; i < s.thickness.size(); ++i)
        if (!std::isfinite(s.thickness[i]) || s.thickness[i] < 0.0f)
            return fail(prefix + "thickness[" + num(i) + "]: not a finite non-negative number");
    for (size_t i = 0; i < s.transparency.size(); ++i)
        if (!(s.transparency[i] >= 0.0f && s.transparency[i] <= 1.0f))
            return fail(prefix + "transparency[" + num(i) + "]: not in [0, 1]");
    for (size_t i = 0; i < s.color.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(s.color[i][c]))
                return fail(prefix + "color[" + num(i) + "]." + "rgb"[c] + ": not a finite number");
    return {};
}

}  // namespace ff
