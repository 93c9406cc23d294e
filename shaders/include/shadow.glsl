// Shadow-buffer projection and percentage-closer filtering (Reeves, Salesin & Cook 1987).
// The includer defines `float shadow_texel(uint index)` returning the composite buffer's depth.
#ifndef FF_SHADOW_GLSL
#define FF_SHADOW_GLSL

// World point -> (u, v, normalized depth d, light-space z). u, v in [-1, 1] inside the map.
vec4 light_project(GpuLight L, vec3 p) {
    vec3 rel = p - L.origin.xyz;
    float x = dot(rel, L.axis_x.xyz);
    float y = dot(rel, L.axis_y.xyz);
    float z = dot(rel, L.direction.xyz);
    vec2 uv = vec2(x * L.axis_x.w, y * L.axis_y.w);
    if (uint(L.origin.w) == FF_LIGHT_SPOT) uv /= max(z, 1e-20);
    return vec4(uv, (z - L.depth.x) / (L.depth.y - L.depth.x), z);
}

// World size of one shadow texel at light-space depth z.
float light_texel_size(GpuLight L, float z) {
    return uint(L.origin.w) == FF_LIGHT_SPOT ? L.depth.z * z : L.depth.z;
}

// Deep-opacity layer spacing in normalized depth.
float dom_spacing(GpuLight L) { return max(L.depth.w, 1e-7); }

// Unit vector from p toward the light, and whether p is inside the light's cone (always for directional).
vec3 light_vector(GpuLight L, vec3 p, out bool inside) {
    if (uint(L.origin.w) == FF_LIGHT_SPOT) {
        vec3 l = normalize(L.origin.xyz - p);
        inside = dot(-l, L.direction.xyz) >= L.direction.w;
        return l;
    }
    inside = true;
    return -L.direction.xyz;
}

// 1D PCF weights for a kernel of k texels (k >= 1) at continuous texel coordinate x (texel i covers
// [i, i + 1)). k samples one texel apart, each bilinear between texel centres, cover k + 1 texels
// starting at `first`: weights (1 - f), 1, ..., 1, f, divided by k. A straight shadow edge on a texel
// boundary therefore gives the lit fraction clamp(0.5 + distance / k, 0, 1).
void pcf_weights_1d(float x, uint k, out int first, out float f) {
    float start = x - 0.5 * float(k);
    first = int(floor(start));
    f = start - floor(start);
}

float pcf_weight(uint i, uint k, float f) {
    if (i == 0u) return 1.0 - f;
    if (i == k) return f;
    return 1.0;
}

// The (k + 1) x (k + 1) texels a PCF lookup of world point p reads: first texel, weight fractions
// and the biased depth to compare. False outside the map (unshadowed).
struct PcfFootprint {
    int fx, fy;
    float ax, ay;
    float d;
};

bool pcf_footprint(GpuLight L, vec3 p, float bias, uint k, out PcfFootprint f) {
    vec4 q = light_project(L, p);
    if (any(greaterThan(abs(q.xy), vec2(1.0))) || q.z < 0.0) return false;
    vec2 tc = (q.xy * 0.5 + 0.5) * float(L.shadow.y);
    pcf_weights_1d(tc.x, k, f.fx, f.ax);
    pcf_weights_1d(tc.y, k, f.fy, f.ay);
    f.d = q.z - bias;
    return true;
}

// Lit fraction of light L at world point p with normalized-depth bias `bias`.
float shadow_pcf(GpuLight L, vec3 p, float bias, uint k) {
    PcfFootprint fp;
    if (!pcf_footprint(L, p, bias, k, fp)) return 1.0;
    uint res = L.shadow.y;
    int fx = fp.fx, fy = fp.fy;
    float ax = fp.ax, ay = fp.ay, d = fp.d;
    float lit = 0.0;
    for (uint j = 0u; j <= k; ++j) {
        int ty = clamp(fy + int(j), 0, int(res) - 1);
        float wy = pcf_weight(j, k, ay);
        for (uint i = 0u; i <= k; ++i) {
            int tx = clamp(fx + int(i), 0, int(res) - 1);
            float occ = shadow_texel(L.shadow.x + uint(ty) * res + uint(tx));
            lit += (d <= occ ? 1.0 : 0.0) * wy * pcf_weight(i, k, ax);
        }
    }
    return lit / float(k * k);
}

#ifdef FF_DOM_LOOKUP
// Deep opacity maps: the transmittance of the hair between light L (index li) and world point p,
// filtered with the same PCF weights as the depth test. The includer defines
// uint hair_nearest_bits(uint index) (the hair depth map) and uint dom_sigma(uint index) (layers).
// Layer k holds the optical depth of hair in [d0 + k s, d0 + (k + 1) s) from the texel's nearest
// hair d0 (the last layer also everything beyond); a point at depth d sees the layers before its
// own and the part of its own layer in front of it (linear within a layer).
float dom_transmittance(GpuLight L, uint li, vec3 p, float bias, uint k) {
    PcfFootprint fp;
    if (!pcf_footprint(L, p, bias, k, fp)) return 1.0;
    uint res = L.shadow.y;
    int fx = fp.fx, fy = fp.fy;
    float ax = fp.ax, ay = fp.ay, d = fp.d;
    uint layers = frame.shadow_mode.y;
    float spacing = dom_spacing(L);
    uint plane = res * res;
    float trans = 0.0;
    for (uint j = 0u; j <= k; ++j) {
        int ty = clamp(fy + int(j), 0, int(res) - 1);
        float wy = pcf_weight(j, k, ay);
        for (uint i = 0u; i <= k; ++i) {
            int tx = clamp(fx + int(i), 0, int(res) - 1);
            uint texel = uint(ty) * res + uint(tx);
            float d0 = uintBitsToFloat(hair_nearest_bits(L.shadow.x + texel));
            float t = 1.0;
            if (d > d0) {
                float x = (d - d0) / spacing;
                float sigma = 0.0;
                for (uint l = 0u; l < layers; ++l) {
                    float f = l + 1u == layers && x > float(layers) ? 1.0 : clamp(x - float(l), 0.0, 1.0);
                    sigma += f * float(dom_sigma((li * layers + l) * plane + texel));
                }
                t = exp(-sigma / FF_DOM_SCALE);
            }
            trans += t * wy * pcf_weight(i, k, ax);
        }
    }
    return trans / float(k * k);
}
#endif

#endif
