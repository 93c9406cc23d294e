// Closest-hit traversal of the CPU-built BVH (engine/accel/bvh.h): a short stack, near child first.
// The includer declares the buffers bvh_nodes (GpuBvhNode[]) and bvh_prims (uint[]), and either
// tri_pos (vec4[], 3 per triangle: the leaves are triangles) or, with FF_BVH_CUSTOM_LEAF defined,
// a function  vec3 bvh_leaf_hit(uint prim, vec3 o, vec3 d)  returning (t, u, v), t < 0 for a miss
// (the reference tracer's mixed triangles and strand segments).
#ifndef FF_BVH_GLSL
#define FF_BVH_GLSL

#include "intersect.glsl"

#define FF_BVH_STACK 64  // engine/accel/bvh.cpp bounds leaf depth by 61 (kBvhMaxDepth)

struct Hit {
    float t;     // < 0: miss
    uint prim;   // global triangle id
    vec2 uv;     // barycentrics of v1 and v2
};

Hit bvh_trace(vec3 o, vec3 d, float tmin, float tmax, bool any_hit) {
    Hit hit;
    hit.t = -1.0;
    hit.prim = 0u;
    hit.uv = vec2(0.0);
    vec3 inv_d = ray_inverse_direction(d);
    uint stack[FF_BVH_STACK];
    uint sp = 0u;
    uint node = 0u;
    float best = tmax;
    // An empty scene is a root with count 0 and left_or_first 0 (a real interior node never has
    // children at index 0): a miss.
    if (floatBitsToUint(bvh_nodes[0].hi.w) == 0u && floatBitsToUint(bvh_nodes[0].lo.w) == 0u) return hit;
    if (intersect_box(o, inv_d, bvh_nodes[0].lo.xyz, bvh_nodes[0].hi.xyz, tmin, best) > best) return hit;
    while (true) {
        GpuBvhNode n = bvh_nodes[node];
        uint first = floatBitsToUint(n.lo.w);
        uint count = floatBitsToUint(n.hi.w);
        if (count > 0u) {
            for (uint i = 0u; i < count; ++i) {
                uint prim = bvh_prims[first + i];
#ifdef FF_BVH_CUSTOM_LEAF
                vec3 r = bvh_leaf_hit(prim, o, d);
#else
                vec3 r = intersect_triangle(o, d, tri_pos[3u * prim].xyz, tri_pos[3u * prim + 1u].xyz,
                                            tri_pos[3u * prim + 2u].xyz);
#endif
                if (r.x > tmin && r.x < best) {
                    best = r.x;
                    hit.t = r.x;
                    hit.prim = prim;
                    hit.uv = r.yz;
                    if (any_hit) return hit;
                }
            }
        } else {
            uint a = first, b = first + 1u;
            float ta = intersect_box(o, inv_d, bvh_nodes[a].lo.xyz, bvh_nodes[a].hi.xyz, tmin, best);
            float tb = intersect_box(o, inv_d, bvh_nodes[b].lo.xyz, bvh_nodes[b].hi.xyz, tmin, best);
            if (ta > tb) {
                float tt = ta; ta = tb; tb = tt;
                uint tn = a; a = b; b = tn;
            }
            if (ta <= best) {
                if (tb <= best && sp < FF_BVH_STACK) stack[sp++] = b;
                node = a;
                continue;
            }
        }
        if (sp == 0u) break;
        node = stack[--sp];
    }
    return hit;
}

#endif
