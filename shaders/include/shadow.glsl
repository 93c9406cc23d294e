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

// A round strand's silhouette in a spot light's perspective view is wider than its diameter by this factor,
// sqrt(1 + s^2), s the tangent of the angle from the light's axis measured across the strand (unit vector `across`
// in the map) at p (camera_strand_half_width; the map's axes have equal scales). 1 for a directional light.
float spot_silhouette_factor(GpuLight L, vec2 across, vec3 p) {
    if (uint(L.origin.w) != FF_LIGHT_SPOT) return 1.0;
    float slope = dot(across, light_project(L, p).xy) / L.axis_x.w;
    return sqrt(1.0 + slope * slope);
}

// World size of one shadow texel at light-space depth z.
float light_texel_size(GpuLight L, float z) {
    return uint(L.origin.w) == FF_LIGHT_SPOT ? L.depth.z * z : L.depth.z;
}

// The same for the hair maps (hair depth, deep opacity), whose window may zoom onto the hair.
vec4 hair_project(GpuLight L, vec3 p) {
    vec4 q = light_project(L, p);
    q.xy = (q.xy - L.hair_map.xy) * L.hair_map.z;
    return q;
}
float hair_texel_size(GpuLight L, float z) { return light_texel_size(L, z) * L.hair_map.w; }

// Deep-opacity layers, counted from a texel's nearest hair depth d0: layer l has thickness s g^l,
// s = the first layer's thickness (normalized depth) and g >= 1 the growth ratio, so layer l spans
// [s B_l, s (B_l + g^l)) with B_l = (g^l - 1) / (g - 1) (B_l = l when g = 1). Thin front layers
// resolve dense hair, where the light dies within a few fibres; growing ones reach the back of it.
float dom_spacing(GpuLight L) { return max(L.depth.w, 1e-7); }
float dom_growth(GpuLight L) { return max(uintBitsToFloat(L.shadow.z), 1.0); }

// Optical depth and transmittance for the deep opacity maps: the walk takes a logarithm per texel
// and a lookup an exponential per tap, and lavapipe's log() alone cost a quarter of the walk. Both
// from the float's exponent bits and a polynomial in the mantissa (least-squares fits, pinned at the
// ends of the octave so that they are continuous and monotonic); tests/gpu/test_shaders.cpp
// checks them against log and exp.
// -ln(x) for x in [2^-126, 1], within 1e-4 (exactly 0 at x = 1).
float fast_neg_log(float x) {
    uint b = floatBitsToUint(x);
    float t = uintBitsToFloat((b & 0x007fffffu) | 0x3f800000u) - 1.0;  // x = 2^e (1 + t)
    float ln_1t = t * (0.99724864 + t * (-0.46980379 + t * (0.22263083 + t * -0.05692849)));
    return -(float(int(b >> 23) - 127) * 0.69314718 + ln_1t);
}
// exp(-y) for y >= 0, within a relative 1.1e-4 (exactly 1 at y = 0); 2^-126 for y beyond ~87.
float fast_exp_neg(float y) {
    float x = max(-y * 1.44269504, -126.0);
    float e = floor(x), f = x - e;  // exp(-y) = 2^e 2^f
    float p = 1.0 + f * (0.69542441 + f * (0.22630749 + f * 0.0782681));
    return uintBitsToFloat(uint(int(e) + 127) << 23) * p;
}

// A strand wider than this (texels) is swept by the deep opacity walk (shadow_hair.comp sweep_band): a thinner
// one's centre-line walk keeps its area exactly, but one of 0.7 texels or more can put more than a texel's area
// into one texel along a diagonal, where coverage is capped.
const float FF_DOM_SWEEP_WIDTH = 0.7;

// The layer holding depth x (units of s, x >= 0), its start and thickness (units of s); `layers`
// when x lies beyond the last layer.
// A walk over at most `layers` boundaries: cheaper than log/exp for the few layers used. dom_layer_from goes on
// from layer l (its start and thickness) for an x at or beyond that start: the same sums in the same order as the
// walk from the front, so the same layer.
uint dom_layer_from(float x, float g, uint layers, uint l, inout float start, inout float thick) {
    while (l < layers && x >= start + thick) {
        start += thick;
        thick *= g;
        ++l;
    }
    return l;
}
uint dom_layer(float x, float g, uint layers, out float start, out float thick) {
    start = 0.0;
    thick = 1.0;
    return dom_layer_from(x, g, layers, 0u, start, thick);
}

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

// The (k + 1) x (k + 1) texels a PCF lookup of a point reads, from its projection q (light_project
// or hair_project): first texel, weight fractions and the biased depth to compare. False outside
// the map (unshadowed).
struct PcfFootprint {
    int fx, fy;
    float ax, ay;
    float d;
};

bool pcf_footprint(vec4 q, uint res, float bias, uint k, out PcfFootprint f) {
    if (any(greaterThan(abs(q.xy), vec2(1.0))) || q.z < 0.0) return false;
    vec2 tc = (q.xy * 0.5 + 0.5) * float(res);
    pcf_weights_1d(tc.x, k, f.fx, f.ax);
    pcf_weights_1d(tc.y, k, f.fy, f.ay);
    f.d = q.z - bias;
    return true;
}

// Lit fraction of light L at world point p with normalized-depth bias `bias`.
float shadow_pcf(GpuLight L, vec3 p, float bias, uint k) {
    PcfFootprint fp;
    if (!pcf_footprint(light_project(L, p), L.shadow.y, bias, k, fp)) return 1.0;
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

// A strand point's own strand near it, in the hair maps' texel coordinates, set up once per point and light
// (dom_self_setup) so that each tap costs a few multiply-adds: the point's two segments q -> p -> r (each its
// start, the reciprocals of its extent and its length), the unit normal n across the strand and dot(n, p), its
// width w in texels and its opacity. w = 0: not a strand point.
struct DomSelf {
    vec2 q, p, inv_qp, inv_pr;
    float len_qp, len_pr;
    vec2 n;
    float c, w, opacity;
};

vec2 dom_self_inverse(vec2 d) { return vec2(d.x != 0.0 ? 1.0 / d.x : 1e30, d.y != 0.0 ? 1.0 / d.y : 1e30); }

DomSelf dom_self_setup(vec2 q, vec2 p, vec2 r, float w, float opacity) {
    DomSelf o;
    o.q = q;
    o.p = p;
    o.inv_qp = dom_self_inverse(p - q);
    o.inv_pr = dom_self_inverse(r - p);
    o.len_qp = length(p - q);
    o.len_pr = length(r - p);
    vec2 d = r - q;
    o.n = dot(d, d) > 0.0 ? normalize(vec2(-d.y, d.x)) : vec2(1.0, 0.0);
    o.c = dot(o.n, p);
    o.w = w;
    o.opacity = opacity;
    return o;
}

// Length of the segment from a (extent reciprocals inv, length len) inside the texel [lo, lo + 1]^2 (slabs).
float texel_line_length(vec2 a, vec2 inv, float len, vec2 lo) {
    if (!(len > 0.0)) return 0.0;
    vec2 t0 = (lo - a) * inv, t1 = (lo + 1.0 - a) * inv;
    float s0 = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), 0.0);
    float s1 = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), 1.0);
    return max(s1 - s0, 0.0) * len;
}

// The fraction of the texel [lo, lo + 1]^2 where dot(n, x) <= c, n a unit vector: dot(n, x) over the texel is
// the sum of two uniform variables of widths |n.x| and |n.y|, whose distribution is a trapezoid.
float texel_below(vec2 n, float c, vec2 lo) {
    float a = max(abs(n.x), abs(n.y)), b = min(abs(n.x), abs(n.y));
    float t = c - (dot(n, lo) + min(n.x, 0.0) + min(n.y, 0.0));  // from the texel's lowest corner
    if (t <= 0.0) return 0.0;
    if (t >= a + b) return 1.0;
    if (b < 1e-6) return t / a;
    if (t < b) return t * t / (2.0 * a * b);
    if (t <= a) return (t - 0.5 * b) / a;
    float u = a + b - t;
    return 1.0 - u * u / (2.0 * a * b);
}

// The optical depth the walk (shaders/shadow_hair.comp) deposits into texel `lo` for the point's own strand:
// -ln(1 - c), c its opacity times its width times its centre line's length in the texel, or for a strand wider
// than FF_DOM_SWEEP_WIDTH texels (the walk's sweep) the texel's area inside its band (across n, through p).
float dom_self_sigma(DomSelf o, vec2 lo) {
    float area;
    if (o.w <= FF_DOM_SWEEP_WIDTH)
        area = o.w * (texel_line_length(o.q, o.inv_qp, o.len_qp, lo) + texel_line_length(o.p, o.inv_pr, o.len_pr, lo));
    else
        area = texel_below(o.n, o.c + 0.5 * o.w, lo) - texel_below(o.n, o.c - 0.5 * o.w, lo);
    return fast_neg_log(1.0 - min(min(area, 1.0) * o.opacity, 0.999));
}

#ifdef FF_DOM_LOOKUP
// Deep opacity maps: the transmittance of the hair between light L (index li) and world point p,
// filtered over a k x k kernel with the same weights as the depth test (k = 1: bilinear), in the
// hair maps' window. `bias` is in normalized depth. The includer defines uint dom_word(uint index)
// reading the deep-opacity buffer, whose texels are records of FF_DOM_RECORD(layers) words (ff_shared.h):
// the nearest hair depth d0 (float bits), then the layers' running sums of optical depth (the last
// layer also holds everything beyond it). A point at depth d sees the layers before its own and the
// part of its own layer in front of it (linear within a layer). A strand point (self.w > 0) leaves out its own
// strand's deposit (dom_self_sigma).
float dom_transmittance(GpuLight L, uint li, vec3 p, float bias, uint k, DomSelf self) {
    PcfFootprint fp;
    uint res = L.shadow.w;
    if (!pcf_footprint(hair_project(L, p), res, bias, k, fp)) return 1.0;
    int fx = fp.fx, fy = fp.fy;
    float ax = fp.ax, ay = fp.ay, d = fp.d;
    uint layers = frame.shadow_mode.y, stride = FF_DOM_RECORD(layers);
    float spacing = dom_spacing(L), growth = dom_growth(L);
    uint first = li * res * res;
    float trans = 0.0;
    for (uint j = 0u; j <= k; ++j) {
        int ty = clamp(fy + int(j), 0, int(res) - 1);
        float wy = pcf_weight(j, k, ay);
        for (uint i = 0u; i <= k; ++i) {
            int tx = clamp(fx + int(i), 0, int(res) - 1);
            uint rec = (first + uint(ty) * res + uint(tx)) * stride;
            float d0 = uintBitsToFloat(dom_word(rec));
            float t = 1.0;
            if (d > d0) {
                float x = (d - d0) / spacing, start, thick;
                uint l = dom_layer(x, growth, layers, start, thick);
                float sigma;
                if (l >= layers) {
                    sigma = float(dom_word(rec + layers));
                } else {
                    float before = l > 0u ? float(dom_word(rec + l)) : 0.0;
                    sigma = before + clamp((x - start) / thick, 0.0, 1.0) * (float(dom_word(rec + 1u + l)) - before);
                }
                // The point's own strand is in the maps too, deposited at the point's own (unbiased) depth into its
                // layer (the walk puts deposits beyond the last layer into the last): the share of it that the
                // lookup reads (all of it from a later layer or beyond the last, the interpolated share in the
                // same layer, none from an earlier one) is taken back out.
                if (self.w > 0.0 && d + bias > d0) {
                    // The own depth lies behind the biased one (bias >= 0): its layer is found by walking on from l
                    // (from the front for a negative bias).
                    float xo = (d + bias - d0) / spacing;
                    bool on = xo >= x;
                    float s0 = on ? start : 0.0, t0 = on ? thick : 1.0;
                    uint own = min(dom_layer_from(xo, growth, layers, on ? l : 0u, s0, t0), layers - 1u);
                    float share = l > own ? 1.0 : l == own ? clamp((x - start) / thick, 0.0, 1.0) : 0.0;
                    if (share > 0.0) sigma = max(sigma - share * dom_self_sigma(self, vec2(tx, ty)) * FF_DOM_SCALE, 0.0);
                }
                t = fast_exp_neg(sigma / FF_DOM_SCALE);
            }
            trans += t * wy * pcf_weight(i, k, ax);
        }
    }
    return trans / float(k * k);
}
#endif

#endif
