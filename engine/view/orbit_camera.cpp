#include "view/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace ff {

static glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback) {
    float len = glm::length(v);
    return len > 1e-20f && std::isfinite(len) ? v / len : fallback;
}

void OrbitCamera::set_home(const CameraDesc& home) {
    home_ = home;
    home_.up = safe_normalize(home.up, {0.0f, 1.0f, 0.0f});
    current_ = home_;
}

float OrbitCamera::distance() const { return glm::length(current_.eye - current_.target); }

void OrbitCamera::orbit(float yaw_deg, float pitch_deg) {
    const glm::vec3 up = home_.up;
    glm::vec3 offset = current_.eye - current_.target;
    float dist = glm::length(offset);
    if (!(dist > 0.0f)) return;
    offset = glm::angleAxis(glm::radians(yaw_deg), up) * offset;
    // Pitch as a change of the polar angle from up, clamped, rather than a free rotation: the view
    // never flips over the top, which is what makes an orbit feel like one.
    glm::vec3 dir = offset / dist;
    float polar = std::acos(std::clamp(glm::dot(dir, up), -1.0f, 1.0f));
    const float margin = glm::radians(1.0f);
    float next = std::clamp(polar - glm::radians(pitch_deg), margin, glm::pi<float>() - margin);
    glm::vec3 right = glm::cross(up, dir);
    if (glm::length(right) > 1e-6f) {
        right = glm::normalize(right);
        offset = glm::angleAxis(polar - next, right) * offset;
    }
    current_.eye = current_.target + offset;
}

void OrbitCamera::pan(float dx_px, float dy_px, uint32_t viewport_height) {
    glm::vec3 forward = safe_normalize(current_.target - current_.eye, {0.0f, 0.0f, -1.0f});
    glm::vec3 right = safe_normalize(glm::cross(forward, home_.up), {1.0f, 0.0f, 0.0f});
    glm::vec3 cam_up = glm::cross(right, forward);
    // World units per pixel at the target's depth.
    float scale = 2.0f * distance() * std::tan(glm::radians(current_.fov_y_deg) * 0.5f) /
                  float(std::max<uint32_t>(viewport_height, 1));
    glm::vec3 move = (-right * dx_px + cam_up * dy_px) * scale;
    current_.eye += move;
    current_.target += move;
}

void OrbitCamera::dolly(float steps, float factor) {
    glm::vec3 offset = current_.eye - current_.target;
    float dist = glm::length(offset);
    if (!(dist > 0.0f)) return;
    // Never closer than a thousandth of the scene camera's distance: a zero offset has no direction.
    float floor = 1e-3f * std::max(glm::length(home_.eye - home_.target), 1e-3f);
    float next = std::max(dist * std::pow(factor, steps), floor);
    current_.eye = current_.target + offset * (next / dist);
}

void OrbitCamera::frame(const Bounds& bounds, float aspect) {
    if (bounds.empty()) return;
    glm::vec3 dir = safe_normalize(current_.eye - current_.target, {0.0f, 0.0f, 1.0f});
    float radius = std::max(0.5f * glm::length(bounds.extent()), 1e-4f);
    float half_y = glm::radians(current_.fov_y_deg) * 0.5f;
    float half_x = std::atan(std::tan(half_y) * std::max(aspect, 1e-3f));
    float half = std::min(half_x, half_y);
    current_.target = bounds.center();
    current_.eye = current_.target + dir * (radius / std::sin(half));
}

CameraDesc OrbitCamera::camera(uint32_t width, uint32_t height) const {
    CameraDesc c = current_;
    c.width = width;
    c.height = height;
    return c;
}

}  // namespace ff
