// Deterministic built-in strand generators and StrandSet helpers.
//
// Generators take a seed and use their own PCG32 stream (not <random> distributions, whose output differs
// between standard libraries), so a given (params, seed) produces the same random choices on every platform.
// They work in world space and leave thickness/transparency/color empty: the scene's material fills them.
#pragma once

#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/geometry.h"
#include "scene/scene.h"

namespace ff {

// PCG32 (O'Neill's permuted congruential generator, XSH-RR output). Small, fast and specified bit for bit.
class Pcg32 {
public:
    explicit Pcg32(uint64_t seed, uint64_t stream = 0x9e3779b97f4a7c15ull);
    uint32_t next_u32();
    float next_float();  // uniform in [0, 1), 24 random bits
    float next_range(float lo, float hi) { return lo + (hi - lo) * next_float(); }

private:
    uint64_t state_ = 0;
    uint64_t inc_ = 1;
};

// Every generator refuses, before allocating, parameters whose count x (segments + 1) exceeds
// max_generated_points (scene.h); the error reads "count x (segments + 1) = ... points exceeds the limit of ...".

// Hair on the cap of a sphere (mesh == nullptr) or on a mesh (area-weighted over triangles whose face normal
// has y > -0.2). Each strand has params.segments + 1 points, an arc length of params.length * (1 +- 15%) before
// curl and wave offsets, leaves along the surface normal and bends toward -Y by params.fall. On a sphere every
// point after the root lies at least 1.02 * radius from the centre.
Result<StrandSet> generate_scalp(const ScalpParams& params, uint32_t seed, const Mesh* mesh);

// Fur: area-weighted roots on the mesh's triangles (uniform barycentric), grown along the interpolated vertex
// normal (the face normal where the mesh has no usable normals) and bent toward -Y by params.bend. Arc length is
// params.length * (1 +- 10%). A mesh with no area gives an empty set.
Result<StrandSet> generate_fur(const FurParams& params, uint32_t seed, const Mesh& mesh);

// Grass blades on the patch centred on params.center (roots at y = center.y) in the XZ plane. Tip height is
// params.height * (1 +- height_jitter); each blade leans in a random direction with a parabolic profile whose
// horizontal reach at the tip is bend * (0.7..1.3) * height.
Result<StrandSet> generate_grass(const GrassParams& params, uint32_t seed);

// Appends src's strands to dst. An attribute array is kept when both sides have it (or one side has no points);
// when only one side has it the result drops it, so attribute arrays always stay empty or one-per-point.
void append(StrandSet& dst, const StrandSet& src);

// world = local * scale + translate; thickness (a diameter) is scaled too.
void apply_placement(StrandSet& strands, float scale, glm::vec3 translate);

// Checks the StrandSet invariants: first[0] == 0, first[] non-decreasing, first.back() == point count,
// attribute arrays empty or one per point, points finite, thickness finite and >= 0, transparency in [0, 1],
// color finite. Errors read "<name>: <field>: <what>".
Result<void> validate(const StrandSet& strands, const std::string& name);

}  // namespace ff
