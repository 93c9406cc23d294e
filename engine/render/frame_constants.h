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
// The hair maps' window of light g's view for deep opacity maps: the hair bounds' image, squared,
// with a small margin (ff_shared.h GpuLight::hair_map); the whole view when the hair fills it or a
// spot light sees it at or behind its near plane.
glm::vec4 hair_window(const gpu::GpuLight& g, const Bounds& hair);
// Deep-opacity layer growth g >= 1 such that `layers` layers, the first `first` thick and each g times
// the one before, span `depth`: first (g^layers - 1) / (g - 1) = depth (g = 1 when uniform layers
// of `first` already reach it).
float dom_growth_for(float first, float depth, uint32_t layers);
// The hair-shadow mode the shaders see (FF_HAIR_SHADOWS_*): none when hair shadows are off.
uint32_t hair_shadows_code(const RenderSettings& s);
// hair_bounds: the strands' bounds (sets the deep-opacity layers' default first thickness and growth).
gpu::GpuFrame make_frame(const Scene& scene, const Bounds& bounds, const Bounds& hair_bounds,
                         const RenderSettings& settings, uint32_t surface_path);

}  // namespace ff
