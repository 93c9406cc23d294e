// Shading of a point on a strand: Eq. 13.3 with S_i from the composite scene-and-hair shadow buffer.
// The includer defines shadow_texel() (see shadow.glsl) and declares `frame`.
#ifndef FF_HAIR_SHADING_GLSL
#define FF_HAIR_SHADING_GLSL

#include "shadow.glsl"
#include "kajiya_kay.glsl"

// S_i: the lit fraction of light L (index li) at world point p on a strand of unit tangent t; 0 outside a
// spot's cone. It depends on the light, the shadow buffers and the strand, not on the camera, so
// hair_shade.comp keeps it between frames while the shadow buffers are kept.
float hair_lit_fraction(GpuLight L, uint li, vec3 p, vec3 t) {
    bool inside;
    light_vector(L, p, inside);
    if (!inside) return 0.0;
    // The strand's own line is in the hair map at its own depth. The bias keeps a lit strand
    // from shadowing itself: a constant number of texels, plus the depth the strand itself
    // spans over the PCF kernel's reach when it is tilted toward the light (slope-scaled).
    float z = light_project(L, p).w;
    float ctl = abs(dot(t, L.direction.xyz));
    float slope = min(ctl / sqrt(max(1.0 - ctl * ctl, 1e-4)), 8.0);
    float reach = 0.5 * float(frame.counts.z) + 1.0;
    float bias = (frame.bias.z + slope * reach) * light_texel_size(L, z) / (L.depth.y - L.depth.x);
    float s = 1.0;
    if (frame.shadow_mode.x == FF_HAIR_SHADOWS_DOM) {
        // The deep opacity maps' own constant bias (their texels are finer) and their kernel's
        // reach. Looked up first: inside dense hair the light is gone (below FF_DOM_DARK) and
        // the meshes' lookup is skipped.
        uint kernel = frame.shadow_mode.z;
        float hair_bias = (frame.bias.w + slope * (0.5 * float(kernel) + 1.0)) * hair_texel_size(L, z) / (L.depth.y - L.depth.x);
        s = dom_transmittance(L, li, p, hair_bias, kernel);
        if (s < FF_DOM_DARK) return 0.0;
    }
    return s * shadow_pcf(L, p, bias, frame.counts.z);
}

// Light L's reflectance of Eq. 13.3 at p, before S_i L_i: Kd sin(theta) + Ks spec. e: unit vector to the eye.
vec3 hair_reflectance(GpuLight L, vec3 p, vec3 t, vec3 e, vec3 kd, GpuHairMaterial m) {
    bool inside;
    vec3 l = light_vector(L, p, inside);
    return kajiya_kay(t, l, e, kd, m.specular.rgb, m.specular.w, m.params.x);
}

#endif
