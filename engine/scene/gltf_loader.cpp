#include "scene/gltf_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string_view>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

#include <sys/stat.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

// Debian's libtinygltf is a compiled library (built with its default STB image and nlohmann JSON
// support), so only the declarations are included here: no TINYGLTF_IMPLEMENTATION, no extra defines.
#include <tiny_gltf.h>

#include "core/text.h"
#include "io/file_read.h"

namespace ff {
namespace {

// Limits on what a file may make us allocate or compute (README, "Limits"). Real meshes for a hair
// renderer (heads, bodies, props) stay far below each of them.
// The .gltf/.glb file, and all its external buffers together: the file is read whole, its buffers too.
constexpr uint64_t kMaxFileBytes = uint64_t{1} << 31;
constexpr uint64_t kMaxExternalBytes = uint64_t{1} << 31;
// Elements of one accessor read from a buffer view (the view check also ties them to bytes in the file).
constexpr size_t kMaxElements = size_t{1} << 24;
// Elements of one accessor without a buffer view: zeros (plus sparse values) that no byte in the file pays for.
constexpr size_t kMaxZeroElements = size_t{1} << 20;
// Components decoded over the whole file: primitives and nodes may reuse one large accessor many times.
constexpr uint64_t kMaxDecodedValues = uint64_t{1} << 28;
// Triangle corners (three per triangle, each at most one output vertex) over all loaded meshes.
constexpr uint64_t kMaxCorners = uint64_t{1} << 25;
// Nesting of JSON arrays and objects: tinygltf recurses once per level (the format itself needs about 8).
constexpr int kMaxJsonDepth = 64;

struct Loader {
    std::string file;  // as shown in messages
    const tinygltf::Model& model;
    std::vector<Mesh> meshes;
    mutable uint64_t decoded = 0;  // components decoded so far, against kMaxDecodedValues
    uint64_t corners = 0;          // triangle corners in `meshes`, against kMaxCorners

    std::unexpected<Error> error(const std::string& field, const std::string& what) const {
        return fail(file + ": " + field + ": " + what);
    }
};

std::string indexed(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

// Images are irrelevant to geometry; accepting them undecoded keeps loading fast and lets files whose
// textures are missing or in formats stb cannot read still load.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

size_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // DOUBLE is not a valid accessor component type in glTF 2.0
    }
}

template <class T>
T load_unaligned(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);  // buffer data carries no alignment guarantee for odd offsets/strides
    return v;
}

// One component as a double (exact for every glTF component type). Normalized integers map to [0, 1]
// or [-1, 1] per the spec's conversion rules.
double decode_component(const uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            double v = load_unaligned<int8_t>(p);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            double v = load_unaligned<uint8_t>(p);
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            double v = load_unaligned<int16_t>(p);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            double v = load_unaligned<uint16_t>(p);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_INT: return load_unaligned<int32_t>(p);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load_unaligned<uint32_t>(p);
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return load_unaligned<float>(p);
        default: return 0.0;
    }
}

// A validated strided range inside a buffer: `count` elements of `element_size` bytes, `stride` apart.
struct Range {
    const uint8_t* data = nullptr;
    size_t stride = 0;
};

// Checks that `count` elements of `element_size` bytes starting `byte_offset` into buffer view `view_index`
// (with the view's stride, or tightly packed when `allow_stride` is false or the view has none) lie inside
// the view, and the view inside its buffer. `field` names what refers to the view, for messages.
Result<Range> view_range(const Loader& ld, const std::string& field, int view_index, size_t byte_offset,
                         size_t count, size_t element_size, bool allow_stride) {
    const auto& m = ld.model;
    if (view_index < 0 || size_t(view_index) >= m.bufferViews.size())
        return ld.error(field, "buffer view index " + std::to_string(view_index) + " out of range (" +
                                   std::to_string(m.bufferViews.size()) + " buffer views)");
    const std::string view_field = indexed("bufferViews", size_t(view_index));
    const tinygltf::BufferView& view = m.bufferViews[size_t(view_index)];
    if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size())
        return ld.error(view_field + ".buffer", "buffer index " + std::to_string(view.buffer) + " out of range");
    const std::vector<unsigned char>& bytes = m.buffers[size_t(view.buffer)].data;
    // Written as subtractions so that huge offsets cannot wrap around.
    if (view.byteOffset > bytes.size() || view.byteLength > bytes.size() - view.byteOffset)
        return ld.error(view_field, "bytes [" + std::to_string(view.byteOffset) + ", " +
                                        std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
                                        ") exceed buffers[" + std::to_string(view.buffer) + "] (" +
                                        std::to_string(bytes.size()) + " bytes)");
    size_t stride = allow_stride && view.byteStride != 0 ? view.byteStride : element_size;
    if (stride < element_size)
        return ld.error(view_field + ".byteStride", std::to_string(stride) + " is smaller than the element size " +
                                                        std::to_string(element_size));
    if (count > 0) {
        // count <= byteLength (every element has at least one byte) keeps (count - 1) * stride in range.
        bool fits = byte_offset <= view.byteLength && count <= view.byteLength;
        if (fits) {
            size_t last = (count - 1) * stride;
            fits = last <= view.byteLength - byte_offset && element_size <= view.byteLength - byte_offset - last;
        }
        if (!fits)
            return ld.error(field, std::to_string(count) + " elements of " + std::to_string(element_size) +
                                       " bytes (stride " + std::to_string(stride) + ") from byteOffset " +
                                       std::to_string(byte_offset) + " exceed " + view_field + " (byteLength " +
                                       std::to_string(view.byteLength) + ")");
    }
    return Range{bytes.data() + view.byteOffset + byte_offset, stride};
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        default: return "a matrix type";
    }
}

// Reads accessor `index` (referred to by `field`) as count * components doubles, applying sparse
// substitution. `type` is the required TINYGLTF_TYPE_*, `integers_only` restricts to index types.
Result<std::vector<double>> read_accessor(const Loader& ld, const std::string& field, int index, int type,
                                          bool integers_only) {
    const auto& m = ld.model;
    if (index < 0 || size_t(index) >= m.accessors.size())
        return ld.error(field, "accessor index " + std::to_string(index) + " out of range (" +
                                   std::to_string(m.accessors.size()) + " accessors)");
    const std::string acc_field = indexed("accessors", size_t(index));
    const tinygltf::Accessor& acc = m.accessors[size_t(index)];
    if (acc.type != type)
        return ld.error(acc_field + ".type", std::string("expected ") + type_name(type) + " for " + field +
                                                 ", got " + type_name(acc.type));
    const size_t csize = component_size(acc.componentType);
    const bool integer_type = acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                              acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                              acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (csize == 0 || (integers_only && (!integer_type || acc.normalized)))
        return ld.error(acc_field + ".componentType",
                        "unsupported component type " + std::to_string(acc.componentType) + " for " + field);
    const size_t comps = type == TINYGLTF_TYPE_SCALAR ? 1 : size_t(type);  // VECn == n in tinygltf
    const size_t element_size = csize * comps;
    // Every bound is checked before anything is allocated: the count comes from the file.
    const size_t max_count = acc.bufferView >= 0 ? kMaxElements : kMaxZeroElements;
    if (acc.count > max_count)
        return ld.error(acc_field + ".count",
                        std::to_string(acc.count) + " elements, more than the limit of " + std::to_string(max_count) +
                            (acc.bufferView >= 0 ? "" : " for an accessor without a buffer view"));
    Range range;
    if (acc.bufferView >= 0) {
        FF_TRY(r, view_range(ld, acc_field, acc.bufferView, acc.byteOffset, acc.count, element_size, true));
        range = r;
    }
    ld.decoded += uint64_t(acc.count) * comps;
    if (ld.decoded > kMaxDecodedValues)
        return ld.error(acc_field, "the file's accessors, as its meshes use them, add up to more than " +
                                       std::to_string(kMaxDecodedValues) + " values");

    std::vector<double> out(acc.count * comps, 0.0);  // no buffer view: zeros (then sparse values)
    if (acc.bufferView >= 0) {
        for (size_t i = 0; i < acc.count; ++i)
            for (size_t c = 0; c < comps; ++c)
                out[i * comps + c] =
                    decode_component(range.data + i * range.stride + c * csize, acc.componentType, acc.normalized);
    }

    if (acc.sparse.isSparse) {
        const std::string sp = acc_field + ".sparse";
        const auto& s = acc.sparse;
        if (s.count < 0 || size_t(s.count) > acc.count)
            return ld.error(sp + ".count", std::to_string(s.count) + " exceeds the accessor count " +
                                               std::to_string(acc.count));
        const size_t isize = component_size(s.indices.componentType);
        if (isize == 0 || s.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            return ld.error(sp + ".indices.componentType", "unsupported " + std::to_string(s.indices.componentType));
        if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
            return ld.error(sp, "negative byteOffset");
        const size_t n = size_t(s.count);
        FF_TRY(ir, view_range(ld, sp + ".indices", s.indices.bufferView, size_t(s.indices.byteOffset), n, isize,
                              false));
        FF_TRY(vr, view_range(ld, sp + ".values", s.values.bufferView, size_t(s.values.byteOffset), n,
                              element_size, false));
        for (size_t k = 0; k < n; ++k) {
            double target = decode_component(ir.data + k * isize, s.indices.componentType, false);
            if (!(target >= 0.0 && target < double(acc.count)))
                return ld.error(sp + ".indices", "index " + std::to_string(target) + " out of range");
            for (size_t c = 0; c < comps; ++c)
                out[size_t(target) * comps + c] =
                    decode_component(vr.data + k * element_size + c * csize, acc.componentType, acc.normalized);
        }
    }
    return out;
}

Result<glm::dmat4> local_transform(const Loader& ld, size_t node_index) {
    const tinygltf::Node& node = ld.model.nodes[node_index];
    const std::string field = indexed("nodes", node_index);
    glm::dmat4 local(1.0);
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) return ld.error(field + ".matrix", "expected 16 numbers");
        local = glm::make_mat4(node.matrix.data());  // glTF matrices are column-major, like glm
    } else {
        glm::dvec3 t(0.0), s(1.0);
        glm::dquat r(1.0, 0.0, 0.0, 0.0);
        if (!node.translation.empty()) {
            if (node.translation.size() != 3) return ld.error(field + ".translation", "expected 3 numbers");
            t = glm::make_vec3(node.translation.data());
        }
        if (!node.rotation.empty()) {
            if (node.rotation.size() != 4) return ld.error(field + ".rotation", "expected 4 numbers");
            const auto& q = node.rotation;  // glTF stores x, y, z, w
            r = glm::dquat(q[3], q[0], q[1], q[2]);
            double len = glm::length(r);
            if (!(len > 0.0)) return ld.error(field + ".rotation", "not a unit quaternion");
            r = r / len;  // the spec requires unit quaternions; exporters round, so renormalize
        }
        if (!node.scale.empty()) {
            if (node.scale.size() != 3) return ld.error(field + ".scale", "expected 3 numbers");
            s = glm::make_vec3(node.scale.data());
        }
        local = glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r) * glm::scale(glm::dmat4(1.0), s);
    }
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(local[c][r])) return ld.error(field, "non-finite transform");
    return local;
}

glm::vec3 unit_or(glm::dvec3 v, glm::vec3 fallback) {
    double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len)) return fallback;
    return glm::vec3(v / len);
}

// Appends one Mesh per triangle primitive of mesh `mesh_index` placed by `world`.
Result<void> add_mesh(Loader& ld, size_t mesh_index, const glm::dmat4& world) {
    const auto& m = ld.model;
    const tinygltf::Mesh& gm = m.meshes[mesh_index];
    const glm::dmat3 linear(world);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
    const bool mirrored = glm::determinant(linear) < 0.0;

    for (size_t p = 0; p < gm.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = gm.primitives[p];
        const std::string field = indexed("meshes", mesh_index) + "." + indexed("primitives", p);
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            if (prim.mode >= TINYGLTF_MODE_POINTS && prim.mode <= TINYGLTF_MODE_LINE_STRIP) continue;
            return ld.error(field + ".mode", "unknown mode " + std::to_string(prim.mode));
        }
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) continue;  // the spec says to skip such primitives

        const std::string pos_field = field + ".attributes.POSITION";
        FF_TRY(raw_pos, read_accessor(ld, pos_field, pos_it->second, TINYGLTF_TYPE_VEC3, false));
        const size_t vertex_count = raw_pos.size() / 3;
        for (size_t i = 0; i < raw_pos.size(); ++i)
            if (!std::isfinite(raw_pos[i]))
                return ld.error(indexed("accessors", size_t(pos_it->second)),
                                "non-finite position at element " + std::to_string(i / 3) + " (" + pos_field + ")");

        // Corner list in primitive order: the indices, or 0..n-1 for non-indexed primitives.
        std::vector<uint32_t> corners;
        if (prim.indices >= 0) {
            FF_TRY(raw_idx, read_accessor(ld, field + ".indices", prim.indices, TINYGLTF_TYPE_SCALAR, true));
            corners.reserve(raw_idx.size());
            for (size_t i = 0; i < raw_idx.size(); ++i) {
                if (raw_idx[i] >= double(vertex_count))
                    return ld.error(field + ".indices", "index " + std::to_string(uint64_t(raw_idx[i])) +
                                                            " at position " + std::to_string(i) +
                                                            " out of range (" + std::to_string(vertex_count) +
                                                            " vertices)");
                corners.push_back(uint32_t(raw_idx[i]));
            }
        } else {
            corners.resize(vertex_count);
            for (size_t i = 0; i < vertex_count; ++i) corners[i] = uint32_t(i);
        }

        // Triangles as (a, b, c) vertex ids, counter-clockwise in world space.
        std::vector<uint32_t> tris;
        auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
            if (a == b || b == c || a == c) return;  // zero area by construction (e.g. strip restarts)
            if (mirrored) std::swap(b, c);
            tris.insert(tris.end(), {a, b, c});
        };
        const size_t n = corners.size();
        if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
            for (size_t i = 0; i + 2 < n; i += 3) emit(corners[i], corners[i + 1], corners[i + 2]);
        } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // Spec: triangle i = (v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]), keeping a consistent winding.
            for (size_t i = 0; i + 2 < n; ++i) emit(corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2]);
        } else {
            // Spec: triangle i = (v[i + 1], v[i + 2], v[0]).
            for (size_t i = 0; i + 2 < n; ++i) emit(corners[i + 1], corners[i + 2], corners[0]);
        }
        if (tris.empty()) continue;
        ld.corners += tris.size();
        if (ld.corners > kMaxCorners)
            return ld.error(field, "the meshes have more than " + std::to_string(kMaxCorners / 3) +
                                       " triangles in total (the limit)");

        auto to_world = [&](size_t v) {
            glm::dvec4 w = world * glm::dvec4(raw_pos[3 * v], raw_pos[3 * v + 1], raw_pos[3 * v + 2], 1.0);
            return glm::vec3(w);
        };

        Mesh mesh;
        mesh.name = gm.name.empty() ? indexed("meshes", mesh_index) : gm.name;
        if (gm.primitives.size() > 1) mesh.name += "/" + std::to_string(p);
        if (prim.material >= 0) {
            if (size_t(prim.material) >= m.materials.size())
                return ld.error(field + ".material", "material index " + std::to_string(prim.material) +
                                                         " out of range");
            const auto& factor = m.materials[size_t(prim.material)].pbrMetallicRoughness.baseColorFactor;
            if (factor.size() >= 3) mesh.color = glm::vec3(float(factor[0]), float(factor[1]), float(factor[2]));
        }

        auto normal_it = prim.attributes.find("NORMAL");
        if (normal_it != prim.attributes.end()) {
            const std::string nrm_field = field + ".attributes.NORMAL";
            FF_TRY(raw_nrm, read_accessor(ld, nrm_field, normal_it->second, TINYGLTF_TYPE_VEC3, false));
            if (raw_nrm.size() != raw_pos.size())
                return ld.error(nrm_field, std::to_string(raw_nrm.size() / 3) + " normals for " +
                                               std::to_string(vertex_count) + " positions");
            // Keep only referenced vertices, in first-use order; remap[v] = new id + 1 (0 = unused).
            std::vector<uint32_t> remap(vertex_count, 0);
            bool degenerate_normals = false;
            for (uint32_t& v : tris) {
                if (remap[v] == 0) {
                    remap[v] = uint32_t(mesh.positions.size()) + 1;
                    mesh.positions.push_back(to_world(v));
                    glm::dvec3 nv(raw_nrm[3 * v], raw_nrm[3 * v + 1], raw_nrm[3 * v + 2]);
                    glm::vec3 nw = unit_or(normal_matrix * nv, glm::vec3(0.0f));
                    degenerate_normals |= nw == glm::vec3(0.0f);
                    mesh.normals.push_back(nw);
                }
                v = remap[v] - 1;
            }
            mesh.indices = std::move(tris);
            if (degenerate_normals) {
                // Zero or non-finite normals in the file: replace those with the area-weighted average of
                // the adjacent faces, so that every normal is a unit vector.
                std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
                for (size_t t = 0; t < mesh.indices.size(); t += 3) {
                    glm::dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]),
                        c(mesh.positions[mesh.indices[t + 2]]);
                    glm::dvec3 face = glm::cross(b - a, c - a);
                    for (int k = 0; k < 3; ++k) sum[mesh.indices[t + k]] += face;
                }
                for (size_t v = 0; v < mesh.normals.size(); ++v)
                    if (mesh.normals[v] == glm::vec3(0.0f)) mesh.normals[v] = unit_or(sum[v], glm::vec3(0, 1, 0));
            }
        } else {
            // Flat shading: every corner gets its own vertex carrying the face normal.
            mesh.positions.reserve(tris.size());
            mesh.normals.reserve(tris.size());
            mesh.indices.reserve(tris.size());
            for (size_t t = 0; t < tris.size(); t += 3) {
                glm::vec3 a = to_world(tris[t]), b = to_world(tris[t + 1]), c = to_world(tris[t + 2]);
                // Zero-area triangles have no direction; any unit vector keeps the "unit normals" invariant.
                glm::vec3 face = unit_or(glm::cross(glm::dvec3(b - a), glm::dvec3(c - a)), glm::vec3(0, 1, 0));
                for (const glm::vec3& q : {a, b, c}) {
                    mesh.indices.push_back(uint32_t(mesh.positions.size()));
                    mesh.positions.push_back(q);
                    mesh.normals.push_back(face);
                }
            }
        }
        for (const glm::vec3& q : mesh.positions)
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                return ld.error(field, "node transform produces non-finite positions");
        ld.meshes.push_back(std::move(mesh));
    }
    return {};
}

// Depth-first over the node trees rooted at `roots`. glTF nodes form strict trees; a node reached twice
// (shared child or cycle) is rejected rather than followed, which also bounds the work on hostile files.
Result<void> walk_nodes(Loader& ld, const std::vector<int>& roots, const std::string& roots_field) {
    const auto& m = ld.model;
    std::vector<uint8_t> visited(m.nodes.size(), 0);
    struct Item {
        int node;
        glm::dmat4 parent;
        std::string field;  // what refers to this node, for messages
    };
    std::vector<Item> stack;
    for (size_t i = roots.size(); i-- > 0;) stack.push_back({roots[i], glm::dmat4(1.0), roots_field});
    while (!stack.empty()) {
        Item item = std::move(stack.back());
        stack.pop_back();
        if (item.node < 0 || size_t(item.node) >= m.nodes.size())
            return ld.error(item.field, "node index " + std::to_string(item.node) + " out of range (" +
                                            std::to_string(m.nodes.size()) + " nodes)");
        const size_t ni = size_t(item.node);
        if (visited[ni]) return ld.error(indexed("nodes", ni), "reached twice (shared child or cycle)");
        visited[ni] = 1;
        FF_TRY(local, local_transform(ld, ni));
        const glm::dmat4 world = item.parent * local;
        const tinygltf::Node& node = m.nodes[ni];
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= m.meshes.size())
                return ld.error(indexed("nodes", ni) + ".mesh", "mesh index " + std::to_string(node.mesh) +
                                                                    " out of range");
            if (auto r = add_mesh(ld, size_t(node.mesh), world); !r) return std::unexpected(r.error());
        }
        for (size_t c = node.children.size(); c-- > 0;)
            stack.push_back({node.children[c], world, indexed("nodes", ni) + ".children"});
    }
    return {};
}

// Where JSON text first nests arrays and objects deeper than `limit` (a byte offset), or npos. Strings are
// skipped, so brackets inside them do not count; malformed text is left to the parser to report.
size_t too_deep_at(std::string_view text, int limit) {
    int depth = 0;
    bool in_string = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;  // the escaped character, whatever it is
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > limit) return i;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return std::string_view::npos;
}

// The JSON a glTF file holds: the whole text, or a .glb's first chunk when it is a JSON chunk (anything
// else is a broken .glb, which tinygltf reports).
std::string_view json_of(const std::vector<unsigned char>& bytes, bool binary) {
    const char* p = reinterpret_cast<const char*>(bytes.data());
    if (!binary) return std::string_view(p, bytes.size());
    if (bytes.size() < 20 || std::memcmp(p + 16, "JSON", 4) != 0) return {};
    uint32_t length;
    std::memcpy(&length, p + 12, 4);  // little-endian, like every machine this builds for
    return std::string_view(p + 20, std::min<size_t>(length, bytes.size() - 20));
}

// File callbacks for tinygltf's external buffers (and, were they decoded, images). Its default reader sizes
// a file with tellg, which fails for a folder, and blocks on a FIFO; these read regular files only, and
// at most kMaxExternalBytes over the whole model.
struct ExternalFiles {
    uint64_t bytes_read = 0;
};

bool fs_exists(const std::string& path, void*) {
    // Anything that exists "exists", so that fs_read can say what it is instead of "not found"; so does a
    // name with a NUL in it (a URI with %00), which fs_read refuses by name.
    struct stat st {};
    return path.find('\0') != std::string::npos || ::stat(path.c_str(), &st) == 0;
}

std::string fs_expand(const std::string& path, void*) { return path; }  // no shell-style expansion

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* files = static_cast<ExternalFiles*>(user);
    const uint64_t left = kMaxExternalBytes - std::min(files->bytes_read, kMaxExternalBytes);
    auto bytes = read_regular_file(path, left);
    if (!bytes) {
        if (err) *err = bytes.error().message;
        return false;
    }
    files->bytes_read += bytes->size();
    *out = std::move(*bytes);
    return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is not supported";
    return false;
}

}  // namespace

Result<std::vector<Mesh>> load_gltf(const std::filesystem::path& path) {
    const std::string file = escaped(path.string());
    // Regular files only: a FIFO would block, a device never end.
    auto read = read_regular_file(path, kMaxFileBytes);
    if (!read) return fail(file + ": file: " + read.error().message);
    const std::vector<unsigned char> bytes = std::move(*read);
    if (bytes.empty()) return fail(file + ": file: empty");
    static_assert(kMaxFileBytes <= std::numeric_limits<unsigned int>::max(), "tinygltf takes the size as unsigned");

    // The magic decides the container; the extension only sharpens the message for a broken .glb.
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (!binary && ext == ".glb") return fail(file + ": header: not a binary glTF (no 'glTF' magic)");

    // tinygltf converts the JSON to its own values recursively: bound the depth before it sees the text.
    if (size_t at = too_deep_at(json_of(bytes, binary), kMaxJsonDepth); at != std::string_view::npos)
        return fail(file + ": json: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (at byte " +
                    std::to_string(binary ? at + 20 : at) + ")");

    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(&skip_image, nullptr);
    ExternalFiles external;
    gltf.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &external});
    std::string err, warn;
    const std::string base_dir = path.parent_path().string();
    bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir)
                     : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                unsigned(bytes.size()), base_dir);
    if (!ok) {
        // One short line: tinygltf's messages span lines and may quote a whole base64 buffer.
        err = one_line(err);
        if (err.empty()) err = "cannot parse";
        // nlohmann's messages carry line and column of a syntax error; everything else is tinygltf's own
        // validation (missing required properties, unreadable external buffers, bad GLB chunks).
        const bool json_error = err.find("json.exception") != std::string::npos;
        return fail(file + (json_error ? ": json: " : ": gltf: ") + err);
    }

    Loader ld{file, model, {}};
    if (!model.nodes.empty()) {
        if (model.defaultScene >= 0 && size_t(model.defaultScene) >= model.scenes.size())
            return fail(file + ": scene: index " + std::to_string(model.defaultScene) + " out of range");
        if (!model.scenes.empty()) {
            size_t s = model.defaultScene >= 0 ? size_t(model.defaultScene) : 0;
            if (auto r = walk_nodes(ld, model.scenes[s].nodes, indexed("scenes", s) + ".nodes"); !r)
                return std::unexpected(r.error());
        } else {
            // No scene: every node that is nobody's child is a root.
            std::vector<uint8_t> is_child(model.nodes.size(), 0);
            for (const auto& node : model.nodes)
                for (int c : node.children)
                    if (c >= 0 && size_t(c) < model.nodes.size()) is_child[size_t(c)] = 1;
            std::vector<int> roots;
            for (size_t i = 0; i < model.nodes.size(); ++i)
                if (!is_child[i]) roots.push_back(int(i));
            if (auto r = walk_nodes(ld, roots, "nodes"); !r) return std::unexpected(r.error());
        }
    } else {
        for (size_t i = 0; i < model.meshes.size(); ++i) {
            if (auto r = add_mesh(ld, i, glm::dmat4(1.0)); !r) return std::unexpected(r.error());
        }
    }
    if (ld.meshes.empty()) return fail(file + ": meshes: no triangle primitives");
    return std::move(ld.meshes);
}

}  // namespace ff
