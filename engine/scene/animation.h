// Animated scenes: what changes from frame to frame, and the scene at one frame.
//   - Files: a mesh's or a hair entry's "file" may hold one printf-style frame pattern, "%d" or "%0Nd"
//     (N = 1..9): "groom.%04d.hair" is groom.0012.hair at frame 12.
//   - Camera: keyframes ("camera": {"keys": [{"frame", "eye", "target", "up", "fov_y"}]}; a key's missing fields
//     are the camera's own), interpolated linearly between keys and held before the first and after the last;
//     or a turntable ("camera": {"turntable": {"frames", "axis", "center", "first_frame"}}), one turn of the eye
//     and target about the axis through the centre every `frames` frames, counter-clockwise seen from the axis's
//     tip (right-handed).
//   - Lights: keyframes of the same form ("keys": [{"frame", "direction", "position", "intensity", "color"}]).
// Frame numbers are integers in [0, max_frame]; a still scene renders the same at every frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"

namespace ff {

struct Scene;

constexpr int64_t max_frame = 9'999'999;

struct CameraKey {
    int64_t frame = 0;
    std::optional<glm::vec3> eye, target, up;
    std::optional<float> fov_y_deg;
};

struct Turntable {
    uint32_t frames = 24;       // frames per full turn
    glm::vec3 axis{0.0f, 1.0f, 0.0f};
    std::optional<glm::vec3> center;  // default: the camera's target
    int64_t first_frame = 1;    // the frame at which the camera is where the scene puts it
};

struct LightKey {
    int64_t frame = 0;
    std::optional<glm::vec3> direction, position, color;
    std::optional<float> intensity;
};

// Whether a path holds a frame pattern; and a pattern's check for the scene parser: "" when it is well formed
// (at most one "%d" / "%0Nd", no other '%'), else what is wrong with it.
bool has_frame_pattern(const std::string& s);
std::string frame_pattern_problem(const std::string& s);
// The pattern with the frame number put in ("%04d", 12 -> "0012"); a string without one is returned as is.
std::string format_frame(const std::string& pattern, int64_t frame);

// Whether anything in the scene changes with the frame (camera, lights, or files).
bool is_animated(const Scene& scene);
// The frame a still render of the scene shows: the first key's or the turntable's first frame; 1 without either.
int64_t first_frame(const Scene& scene);
// The frames the scene's animation spans: from the first key (or the turntable's first frame) to the last key (or
// the turntable's last frame, first + frames - 1); none for a scene without keys or turntable.
std::optional<std::pair<int64_t, int64_t>> scene_frame_range(const Scene& scene);
// The scene as it is at `frame`: camera and lights interpolated, frame patterns in file names resolved.
Scene scene_at_frame(const Scene& scene, int64_t frame);

}  // namespace ff
