// Every pass's shaders and the layout C++ gives each (binding types in binding order, push-constant size), built
// from the binding numbers and push structs of ff_shared.h. Pipelines are made from these; ff_check_shaders
// (shaders/check_shaders.cpp) compares each with its compiled SPIR-V at build time.
#pragma once

#include <vector>

#include "vk/resources.h"

namespace ff::shaders {

extern const vk::ShaderInterface surface_bvh, surface_rq, surface_edges, hair_shade, lod, raytrace, resolve, shadow_mesh,
    shadow_hair, shadow_composite, strand, strand_bin, tile_depth, strand_scan, strand_sort, strand_tile;
extern const char* const shadow_mesh_frag;  // shadow_mesh's fragment stage (it binds nothing)

// All of the above, for the build-time check.
const std::vector<const vk::ShaderInterface*>& all();

// Workgroups of FF_LINEAR_GROUP invocations for n items of a grid-stride shader: at least 1, at most 65535 (a
// dispatch's limit per dimension; the shader's loop covers the rest).
uint32_t linear_groups(uint32_t n);

}  // namespace ff::shaders
