// Shading of a point on a strand: Eq. 13.3 with S_i from the composite scene-and-hair shadow buffer.
// The includer defines shadow_texel() (see shadow.glsl) and declares `frame`.
#ifndef FF_HAIR_SHADING_GLSL
#define FF_HAIR_SHADING_GLSL

#include "shadow.glsl"
#include "kajiya_kay.glsl"
#include "thinning.glsl"

// A point on a strand: its neighbours q and r along the strand (either may equal p), unit tangent, width,
// opacity and strand.
struct HairPoint {
    vec3 q, p, r, t;
    float w, opacity;
    uint strand;
};

// The point's own strand as the deep opacity walk (shaders/shadow_hair.comp) deposited it around p in light L's
// maps: its segments q -> p -> r in texel coordinates, its width in texels (a spot light's silhouette widening
// included) and opacity, after the walk's thinning (thin_px > 0: the same per-strand key; the walk decides by
// the root's width, this by the point's, which differ only for tapered strands near the threshold). A thinned
// strand deposited nothing (w = 0).
DomSelf dom_self(GpuLight L, HairPoint h, float thin_px) {
    float res = float(L.shadow.w);
    vec4 hp = hair_project(L, h.p);
    vec2 p = (hp.xy * 0.5 + 0.5) * res;
    vec2 q = (hair_project(L, h.q).xy * 0.5 + 0.5) * res;
    vec2 r = (hair_project(L, h.r).xy * 0.5 + 0.5) * res;
    float w = h.w / hair_texel_size(L, max(hp.w, 1e-6));
    if (thin_px > 0.0) {
        float f = thinning_fraction(w, thin_px);
        w = thinning_key(h.strand) < f ? w / f : 0.0;
    }
    vec2 d = r - q;
    if (dot(d, d) > 0.0) w *= spot_silhouette_factor(L, normalize(vec2(-d.y, d.x)), h.p);
    return dom_self_setup(q, p, r, w, h.opacity);
}

// S_i: the lit fraction of light L (index li) at the strand point h; 0 outside a spot's cone. It depends on
// the light, the shadow buffers and the strand, not on the camera, so hair_shade.comp keeps it between frames
// while the shadow buffers are kept. The deep opacity maps leave out the point's own strand (dom_self; thin_px:
// their walks' thinning).
float hair_lit_fraction(GpuLight L, uint li, HairPoint h, float thin_px) {
    vec3 p = h.p, t = h.t;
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
        // The deep opacity maps' own constant bias (their texels are finer; small, as the lookup takes the
        // point's own strand out) and their kernel's reach, for the depth a tilted strand's own deposit spans.
        // Looked up first: inside dense hair the light is gone (below FF_DOM_DARK) and the meshes' lookup is
        // skipped.
        uint kernel = frame.shadow_mode.z;
        float hair_bias = (frame.bias.w + slope * (0.5 * float(kernel) + 1.0)) * hair_texel_size(L, z) / (L.depth.y - L.depth.x);
        s = dom_transmittance(L, li, p, hair_bias, kernel, dom_self(L, h, thin_px));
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
