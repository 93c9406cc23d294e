// Hair shading, the seed's Eq. 13.3 (Kajiya & Kay 1989 with LeBlanc et al.'s shadow term):
//   I = Ka + sum_i S_i L_i (Kd sin(theta) + Ks max(0, cos(theta + phi - pi - psi))^n)
// t: unit tangent, root to tip; l: unit vector to the light; e: unit vector to the eye;
// theta = angle(t, l), phi = angle(t, e), both in [0, pi]. The specular peak lies on the cone of
// mirror directions around t (theta + phi = pi), shifted by psi. One function for every hair method;
// tests/gpu compares it with the C++ reference in engine/render/shading_reference.h.
#ifndef FF_KAJIYA_KAY_GLSL
#define FF_KAJIYA_KAY_GLSL

// Reflectance of one light, before S_i L_i: Kd sin(theta) + Ks spec.
vec3 kajiya_kay(vec3 t, vec3 l, vec3 e, vec3 kd, vec3 ks, float shininess, float shift) {
    float ct = clamp(dot(t, l), -1.0, 1.0);
    float cp = clamp(dot(t, e), -1.0, 1.0);
    // theta, phi in [0, pi]: their sines are the non-negative roots. No acos (Mesa's is a low-order
    // approximation): cos(theta + phi - pi - psi) = -(cos(theta + phi) cos(psi) + sin(theta + phi) sin(psi)).
    float st = sqrt(max(0.0, 1.0 - ct * ct));
    float sp = sqrt(max(0.0, 1.0 - cp * cp));
    float c = -((ct * cp - st * sp) * cos(shift) + (st * cp + ct * sp) * sin(shift));
    float spec = c > 0.0 ? pow(c, shininess) : 0.0;
    return kd * st + ks * spec;
}

#endif
