#include "scene/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"

namespace ff {

namespace {

// The pattern's place in `s`: [begin, end) and its zero-padded width (0: none), or begin = npos.
struct Pattern {
    size_t begin = std::string::npos, end = 0;
    int width = 0;
};

Pattern find_pattern(const std::string& s) {
    Pattern p;
    for (size_t i = s.find('%'); i != std::string::npos; i = s.find('%', i + 1)) {
        size_t j = i + 1;
        int width = 0;
        if (j < s.size() && s[j] == '0') {
            ++j;
            if (j < s.size() && s[j] >= '1' && s[j] <= '9') width = s[j++] - '0';
            else return {};  // "%0" without a width
        }
        if (j < s.size() && s[j] == 'd') return {i, j + 1, width};
        return {};
    }
    return p;
}

template <class T>
T lerp(const T& a, const T& b, float t) {
    return a + (b - a) * t;
}

// The two keys around `frame` and the weight of the second: keys sorted by frame, at least one.
template <class Key>
std::tuple<const Key*, const Key*, float> bracket(const std::vector<Key>& keys, int64_t frame) {
    if (frame <= keys.front().frame) return {&keys.front(), &keys.front(), 0.0f};
    if (frame >= keys.back().frame) return {&keys.back(), &keys.back(), 0.0f};
    auto hi = std::upper_bound(keys.begin(), keys.end(), frame, [](int64_t f, const Key& k) { return f < k.frame; });
    auto lo = hi - 1;
    return {&*lo, &*hi, float(double(frame - lo->frame) / double(hi->frame - lo->frame))};
}

template <class V>
V field(const std::optional<V>& key_value, const V& base) {
    return key_value ? *key_value : base;
}

}  // namespace

bool has_frame_pattern(const std::string& s) { return find_pattern(s).begin != std::string::npos; }

std::string frame_pattern_problem(const std::string& s) {
    size_t percents = std::count(s.begin(), s.end(), '%');
    if (percents == 0) return "";
    Pattern p = find_pattern(s);
    if (p.begin == std::string::npos)
        return "a '%' that is not a frame pattern (expected \"%d\" or \"%0Nd\" with N in 1..9)";
    if (percents > 1) return "more than one '%' (expected one frame pattern, \"%d\" or \"%0Nd\")";
    return "";
}

std::string format_frame(const std::string& pattern, int64_t frame) {
    Pattern p = find_pattern(pattern);
    if (p.begin == std::string::npos) return pattern;
    char digits[32];
    std::snprintf(digits, sizeof digits, "%0*lld", p.width, (long long)frame);
    return pattern.substr(0, p.begin) + digits + pattern.substr(p.end);
}

bool is_animated(const Scene& s) {
    if (!s.camera_keys.empty() || s.turntable) return true;
    for (const LightDesc& l : s.lights)
        if (!l.keys.empty()) return true;
    for (const MeshDesc& m : s.meshes)
        if (has_frame_pattern(m.file.string())) return true;
    for (const HairDesc& h : s.hair)
        if (has_frame_pattern(h.file.string())) return true;
    return false;
}

int64_t first_frame(const Scene& s) {
    std::optional<int64_t> first;
    auto take = [&](int64_t f) { first = first ? std::min(*first, f) : f; };
    if (!s.camera_keys.empty()) take(s.camera_keys.front().frame);
    if (s.turntable) take(s.turntable->first_frame);
    for (const LightDesc& l : s.lights)
        if (!l.keys.empty()) take(l.keys.front().frame);
    return first.value_or(1);
}

std::optional<std::pair<int64_t, int64_t>> scene_frame_range(const Scene& s) {
    std::optional<std::pair<int64_t, int64_t>> r;
    auto take = [&](int64_t lo, int64_t hi) {
        r = r ? std::pair{std::min(r->first, lo), std::max(r->second, hi)} : std::pair{lo, hi};
    };
    if (!s.camera_keys.empty()) take(s.camera_keys.front().frame, s.camera_keys.back().frame);
    if (s.turntable) take(s.turntable->first_frame, s.turntable->first_frame + s.turntable->frames - 1);
    for (const LightDesc& l : s.lights)
        if (!l.keys.empty()) take(l.keys.front().frame, l.keys.back().frame);
    if (r) r->second = std::min(r->second, max_frame);
    return r;
}

Scene scene_at_frame(const Scene& scene, int64_t frame) {
    Scene s = scene;
    CameraDesc& c = s.camera;
    if (!scene.camera_keys.empty()) {
        auto [a, b, t] = bracket(scene.camera_keys, frame);
        const CameraDesc& base = scene.camera;
        c.eye = lerp(field(a->eye, base.eye), field(b->eye, base.eye), t);
        c.target = lerp(field(a->target, base.target), field(b->target, base.target), t);
        c.up = lerp(field(a->up, base.up), field(b->up, base.up), t);
        c.fov_y_deg = lerp(field(a->fov_y_deg, base.fov_y_deg), field(b->fov_y_deg, base.fov_y_deg), t);
    } else if (const auto& tt = scene.turntable) {
        // The angle from the frame count in double, so that frame first + frames is the start again to rounding.
        const int64_t steps = ((frame - tt->first_frame) % int64_t(tt->frames) + tt->frames) % tt->frames;
        const double angle = 2.0 * M_PI * double(steps) / double(tt->frames);
        const glm::vec3 center = tt->center ? *tt->center : scene.camera.target;
        const glm::quat q = glm::angleAxis(float(angle), glm::normalize(tt->axis));
        c.eye = center + q * (scene.camera.eye - center);
        c.target = center + q * (scene.camera.target - center);
        c.up = q * scene.camera.up;
    }
    for (size_t i = 0; i < s.lights.size(); ++i) {
        const LightDesc& base = scene.lights[i];
        if (base.keys.empty()) continue;
        auto [a, b, t] = bracket(base.keys, frame);
        LightDesc& l = s.lights[i];
        l.position = lerp(field(a->position, base.position), field(b->position, base.position), t);
        glm::vec3 d = lerp(field(a->direction, base.direction), field(b->direction, base.direction), t);
        // Opposite directions in two keys would pass through zero halfway: keep the nearer key's then.
        l.direction = glm::length(d) > 1e-6f ? glm::normalize(d) : (t < 0.5f ? field(a->direction, base.direction)
                                                                                : field(b->direction, base.direction));
        l.color = lerp(field(a->color, base.color), field(b->color, base.color), t);
        l.intensity = lerp(field(a->intensity, base.intensity), field(b->intensity, base.intensity), t);
    }
    for (MeshDesc& m : s.meshes) m.file = format_frame(m.file.string(), frame);
    for (HairDesc& h : s.hair) h.file = format_frame(h.file.string(), frame);
    return s;
}

}  // namespace ff
