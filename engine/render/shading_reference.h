// C++ reference of the hair shading model, Eq. 13.3 of the seed (Kajiya & Kay 1989 with LeBlanc et al.'s
// shadow term), in double precision:
//   I = Ka + sum_i S_i L_i (Kd sin(theta) + Ks max(0, cos(theta + phi - pi - psi))^n)
// theta = angle(t, l), phi = angle(t, e), both in [0, pi]; t the unit tangent, l the unit vector to the
// light, e the unit vector to the eye. Written from the definition, independently of the shader
// (shaders/include/kajiya_kay.glsl), which tests/gpu/test_shaders.cpp compares with it.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include <glm/glm.hpp>

namespace ff {

// Angle between two unit vectors in [0, pi]; the dot product is clamped so that vectors a rounding
// error longer than 1 still give a finite angle.
inline double unit_angle(glm::dvec3 a, glm::dvec3 b) { return std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)); }

// Kajiya-Kay specular lobe max(0, cos(theta + phi - pi - psi))^n: 1 on the (shifted) mirror cone
// theta + phi = pi + psi, falling off with the angular distance from it.
inline double kajiya_kay_specular(glm::dvec3 t, glm::dvec3 l, glm::dvec3 e, double shininess, double shift) {
    const double c = std::cos(unit_angle(t, l) + unit_angle(t, e) - std::numbers::pi - shift);
    return c > 0.0 ? std::pow(c, shininess) : 0.0;
}

// Reflectance of one light before S_i L_i: Kd sin(theta) + Ks spec.
inline glm::dvec3 kajiya_kay_reference(glm::dvec3 t, glm::dvec3 l, glm::dvec3 e, glm::dvec3 kd, glm::dvec3 ks,
                                       double shininess, double shift) {
    return kd * std::sin(unit_angle(t, l)) + ks * kajiya_kay_specular(t, l, e, shininess, shift);
}

// One light as seen from the shaded point: unit vector l toward it, radiance L_i and shadow factor S_i
// (the lit fraction, 1 = unshadowed).
struct ReferenceLight {
    glm::dvec3 l;
    glm::dvec3 radiance;
    double shadow = 1.0;
};

// The whole of Eq. 13.3 at one point of a hair with material (Ka, Kd, Ks, n, psi).
inline glm::dvec3 hair_intensity_reference(glm::dvec3 t, glm::dvec3 e, glm::dvec3 ka, glm::dvec3 kd, glm::dvec3 ks,
                                           double shininess, double shift, std::span<const ReferenceLight> lights) {
    glm::dvec3 sum = ka;
    for (const ReferenceLight& light : lights)
        sum += light.shadow * light.radiance * kajiya_kay_reference(t, light.l, e, kd, ks, shininess, shift);
    return sum;
}

}  // namespace ff
