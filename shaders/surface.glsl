// Surface pass: hairless surfaces ray traced, one primary ray per pixel sample (spp x spp stratified
// samples per pixel), Lambert shading with composite-shadow-buffer PCF.
// Output: the hairless layer, premultiplied (colour, coverage) before the background, and the
// distance along the primary ray to the nearest surface (+inf where there is none).
#extension GL_GOOGLE_include_directive : require
#include "ff_shared.h"
#include "frame.glsl"
#include "camera.glsl"

layout(local_size_x = FF_TILE_X, local_size_y = FF_TILE_Y) in;

layout(set = 0, binding = FF_B_SURFACE_TRI_POS, std430) readonly buffer TriPos { vec4 tri_pos[]; };
layout(set = 0, binding = FF_B_SURFACE_TRI_NRM, std430) readonly buffer TriNrm { vec4 tri_nrm[]; };
layout(set = 0, binding = FF_B_SURFACE_MATERIALS, std430) readonly buffer Materials { GpuMeshMaterial materials[]; };
layout(set = 0, binding = FF_B_SURFACE_NODES, std430) readonly buffer Nodes { GpuBvhNode bvh_nodes[]; };
layout(set = 0, binding = FF_B_SURFACE_PRIMS, std430) readonly buffer Prims { uint bvh_prims[]; };
layout(set = 0, binding = FF_B_SURFACE_SHADOW, std430) readonly buffer Shadow { float shadow_map[]; };
layout(set = 0, binding = FF_B_SURFACE_OUT_COLOR, std430) writeonly buffer OutColor { vec4 out_color[]; };
layout(set = 0, binding = FF_B_SURFACE_OUT_DEPTH, std430) writeonly buffer OutDepth { float out_depth[]; };
layout(set = 0, binding = FF_B_SURFACE_OPACITY, std430) readonly buffer Opacity { uint dom[]; };
layout(set = 0, binding = FF_B_SURFACE_EDGES, std430) readonly buffer Edges { uint edges[]; };  // surface_edges.comp
layout(push_constant) uniform PushBlock { GpuSurfacePush pc; };

float shadow_texel(uint i) { return shadow_map[i]; }
uint dom_word(uint i) { return dom[i]; }
#define FF_DOM_LOOKUP
#include "shadow.glsl"
#include "bvh.glsl"

#ifdef FF_RAYQUERY
#extension GL_EXT_ray_query : require
layout(set = 0, binding = FF_B_SURFACE_TLAS) uniform accelerationStructureEXT tlas;

Hit trace(vec3 o, vec3 d) {
    rayQueryEXT q;
    rayQueryInitializeEXT(q, tlas, gl_RayFlagsOpaqueEXT, 0xff, o, 0.0, d, 1e30);
    while (rayQueryProceedEXT(q)) {
    }
    Hit h;
    h.t = -1.0;
    h.prim = 0u;
    h.uv = vec2(0.0);
    if (rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionTriangleEXT) {
        h.t = rayQueryGetIntersectionTEXT(q, true);
        h.prim = uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, true)) +
                 uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, true));
        h.uv = rayQueryGetIntersectionBarycentricsEXT(q, true);
    }
    return h;
}
#else
Hit trace(vec3 o, vec3 d) { return bvh_trace(o, d, 0.0, 1e30, false); }
#endif

// Lambert shading of a surface point with shadows: ambient*albedo + sum S_i L_i albedo max(0, n.l).
vec3 shade_surface(vec3 p, vec3 n, vec3 albedo) {
    vec3 c = frame.ambient.rgb * albedo;
    for (uint i = 0u; i < frame.counts.x; ++i) {
        GpuLight L = frame.lights[i];
        bool inside;
        vec3 l = light_vector(L, p, inside);
        float ndl = dot(n, l);
        if (!inside || ndl <= 0.0) continue;
        // Normal offset (in texels at p) moves the lookup off the surface, which removes acne on
        // surfaces facing the light; the depth bias covers the rest. Both scale with the texel.
        float z = light_project(L, p).w;
        float texel = light_texel_size(L, z);
        vec3 q = p + n * (frame.bias.x * texel * sqrt(max(0.0, 1.0 - ndl * ndl)));
        float bias = frame.bias.y * texel / (L.depth.y - L.depth.x);
        float s = shadow_pcf(L, q, bias, frame.counts.z);
        if (frame.shadow_mode.x == FF_HAIR_SHADOWS_DOM && s > 0.0)
            s *= dom_transmittance(L, i, q, bias * L.hair_map.w, frame.shadow_mode.z, dom_self_setup(vec2(0.0), vec2(0.0), vec2(0.0), 0.0, 0.0));
        c += s * L.radiance.rgb * albedo * ndl;
    }
    return c;
}

void main() {
    GpuCamera cam = frame.camera;
    uvec2 px = gl_GlobalInvocationID.xy;
    if (pc.mode == FF_SURFACE_LISTED) {
        // Listed pixel j: workgroup (j / 64 % FF_REDO_ROW, j / 64 / FF_REDO_ROW), invocation j % 64.
        uint j = (gl_WorkGroupID.y * FF_REDO_ROW + gl_WorkGroupID.x) * (FF_TILE_X * FF_TILE_Y) + gl_LocalInvocationIndex;
        if (j >= edges[FF_EDGES_COUNT]) return;
        uint listed = edges[FF_EDGES_LIST + j];
        px = uvec2(listed % cam.size.x, listed / cam.size.x);
    }
    if (px.x >= cam.size.x || px.y >= cam.size.y) return;
    uint spp = max(pc.spp, 1u);
    vec3 sum = vec3(0.0);
    float hits = 0.0;
    float nearest = uintBitsToFloat(0x7f800000u);
    for (uint sy = 0u; sy < spp; ++sy) {
        for (uint sx = 0u; sx < spp; ++sx) {
            vec2 sub = (vec2(sx, sy) + 0.5) / float(spp);
            vec3 d = camera_ray(cam, vec2(px) + sub);
            Hit h = trace(cam.eye.xyz, d);
            if (h.t < 0.0) continue;
            uint b = 3u * h.prim;
            vec3 n = normalize((1.0 - h.uv.x - h.uv.y) * tri_nrm[b].xyz + h.uv.x * tri_nrm[b + 1u].xyz +
                               h.uv.y * tri_nrm[b + 2u].xyz);
            if (dot(n, d) > 0.0) n = -n;  // two-sided: the normal faces the viewer
            vec3 p = cam.eye.xyz + h.t * d;
            vec3 albedo = materials[uint(tri_pos[b].w)].albedo.rgb;
            sum += shade_surface(p, n, albedo);
            hits += 1.0;
            nearest = min(nearest, h.t);
        }
    }
    float inv = 1.0 / float(spp * spp);
    uint idx = px.y * cam.size.x + px.x;
    out_color[idx] = vec4(sum * inv, hits * inv);
    out_depth[idx] = nearest;
}
