// CPU-side geometry shared by loaders, generators, acceleration structures and passes.
// All coordinates are world space (right-handed, Y up) once a scene entry's placement is applied.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace ff {

// Triangles. normals has one entry per position; a primitive without normals gets flat normals,
// which means its vertices are not shared between triangles.
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<uint32_t> indices;  // 3 per triangle
    glm::vec3 color{0.8f};          // albedo, linear RGB
    size_t triangle_count() const { return indices.size() / 3; }
};

// Polylines with per-point attributes. Strand s owns points [first[s], first[s + 1]); points run
// from root to tip. thickness is a diameter in world units. Attribute arrays are either empty
// (not present) or have one entry per point.
struct StrandSet {
    std::vector<uint32_t> first{0};  // size strand_count() + 1
    std::vector<glm::vec3> points;
    std::vector<float> thickness;
    std::vector<float> transparency;  // 0 = opaque, 1 = invisible
    std::vector<glm::vec3> color;     // linear RGB

    size_t strand_count() const { return first.size() - 1; }
    size_t point_count() const { return points.size(); }
    size_t segment_count() const { return points.size() - strand_count(); }  // strands with >= 1 point
};

// The largest strand file (.hair, .tfx) that is read: 2 GiB, a hundred times a dense groom (50K strands x 32
// points is 19 MB as .hair) and more than one device buffer holds, so only a broken or hostile file meets it.
inline constexpr uint64_t max_strand_file_bytes = uint64_t{2} << 30;

struct Bounds {
    glm::vec3 lo{1e30f};
    glm::vec3 hi{-1e30f};
    void grow(const glm::vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void grow(const Bounds& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x; }
    glm::vec3 center() const { return 0.5f * (lo + hi); }
    glm::vec3 extent() const { return hi - lo; }
    // Corner i (0..7): bit 0 picks hi.x, bit 1 hi.y, bit 2 hi.z.
    glm::vec3 corner(int i) const { return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; }
};

}  // namespace ff
