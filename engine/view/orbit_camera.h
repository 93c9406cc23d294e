// The viewer's camera: orbits, pans and dollies around a target, starting from (and resettable to)
// the scene's own camera. The orbit axis is the scene camera's up vector, so a scene authored with
// a tilted up still turns about its own vertical.
#pragma once

#include "scene/geometry.h"
#include "scene/scene.h"

namespace ff {

class OrbitCamera {
public:
    OrbitCamera() = default;
    explicit OrbitCamera(const CameraDesc& home) { set_home(home); }

    void set_home(const CameraDesc& home);  // also resets to it
    void reset() { current_ = home_; }
    const CameraDesc& home() const { return home_; }

    // Turns the eye about the target: yaw about the up axis, pitch towards it (kept 1 degree short
    // of the poles, where the view direction would become parallel to up).
    void orbit(float yaw_deg, float pitch_deg);
    // Moves eye and target together by a screen-space offset, so that the point at the target's depth
    // follows the mouse: dx right, dy down, in pixels of a viewport `viewport_height` tall.
    void pan(float dx_px, float dy_px, uint32_t viewport_height);
    // Scales the distance to the target by factor^steps (steps > 0 comes closer).
    void dolly(float steps, float factor = 0.85f);
    // Keeps the view direction and fits a sphere around the bounds into the narrower field of view.
    void frame(const Bounds& bounds, float aspect);

    // The current view at a given image size.
    CameraDesc camera(uint32_t width, uint32_t height) const;
    float distance() const;

private:
    CameraDesc home_, current_;
};

}  // namespace ff
