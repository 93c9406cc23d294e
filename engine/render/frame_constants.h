// Builds the per-frame uniform block (ff_shared.h GpuFrame) from the scene description.
#pragma once

#include "ff_shared.h"
#include "render/settings.h"
#include "scene/geometry.h"
#include "scene/scene.h"

namespace ff {

gpu::GpuCamera make_camera(const CameraDesc& camera);
// A light and its shadow-buffer projection: directional lights get an orthographic map fitted to
// the scene bounds, spot lights a perspective map covering the cone and the bounds' depth range.
gpu::GpuLight make_light(const LightDesc& light, const Bounds& bounds, uint32_t shadow_res, uint32_t shadow_offset);
// hair_bounds: the strands' bounds (sets the default deep-opacity layer spacing).
gpu::GpuFrame make_frame(const Scene& scene, const Bounds& bounds, const Bounds& hair_bounds,
                         const RenderSettings& settings, uint32_t surface_path);

}  // namespace ff
