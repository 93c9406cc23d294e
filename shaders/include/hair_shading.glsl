// Shading of a point on a strand: Eq. 13.3 with S_i from the composite scene-and-hair shadow buffer.
// The includer defines shadow_texel() (see shadow.glsl) and declares `frame`.
#ifndef FF_HAIR_SHADING_GLSL
#define FF_HAIR_SHADING_GLSL

#include "shadow.glsl"
#include "kajiya_kay.glsl"

// p: world point, t: unit tangent (root to tip), kd: diffuse colour, m: material.
vec3 shade_hair(vec3 p, vec3 t, vec3 kd, GpuHairMaterial m) {
    vec3 e = normalize(frame.camera.eye.xyz - p);
    vec3 c = m.ambient.rgb;
    for (uint i = 0u; i < frame.counts.x; ++i) {
        GpuLight L = frame.lights[i];
        bool inside;
        vec3 l = light_vector(L, p, inside);
        if (!inside) continue;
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
            s = dom_transmittance(L, i, p, hair_bias, kernel);
            if (s < FF_DOM_DARK) continue;
        }
        s *= shadow_pcf(L, p, bias, frame.counts.z);
        if (s <= 0.0) continue;
        c += s * L.radiance.rgb * kajiya_kay(t, l, e, kd, m.specular.rgb, m.specular.w, m.params.x);
    }
    return c;
}

#endif
