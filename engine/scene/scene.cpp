// Scene file parsing (JSON, nlohmann::json) and the built-in default scene.
//
// The parser is strict about values (every error names the file and the JSON path of the field) and lenient
// about unknown keys (a warning each), so that a typo never silently changes a render but an extra annotation
// key never blocks one.
#include "scene/scene.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/text.h"
#include "io/file_read.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Thrown inside the parser only; parse_scene_json turns it into an ff::Error. Exceptions keep the many small
// readers below free of error plumbing, and never cross the public API.
struct ParseFailure {
    std::string message;
};

// Every number must be finite as a float and small enough that the float arithmetic done on it later (differences,
// squared lengths) cannot overflow: 1e18 squared is 1e36, below FLT_MAX (3.4e38).
constexpr double max_magnitude = 1e18;
constexpr uint32_t max_count = 10'000'000;
constexpr uint32_t max_segments = 1000;
constexpr int max_json_depth = 64;  // the format nests 4 deep; this only stops pathological input
constexpr std::uintmax_t max_file_bytes = 64u << 20;

std::string format_number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// "got ..." part of a type/range error: the value itself when it is short, else its kind.
std::string describe(const json& j) {
    switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return format_number(j.get<double>());
    case json::value_t::string: return quote_value(j.get<std::string>());
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "an unsupported value";
    }
}

// A closed, open or half-open interval for numeric fields, printed in messages as "(0, 90)", "[0, 1]", ">= 0".
struct Range {
    double lo = -max_magnitude, hi = max_magnitude;
    bool lo_open = false, hi_open = false;

    bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    std::string text() const {
        bool has_lo = lo > -max_magnitude, has_hi = hi < max_magnitude;
        if (has_lo && has_hi)
            return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
                   (hi_open ? ")" : "]");
        if (has_lo) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
        if (has_hi) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
        return "";
    }
};

constexpr Range any_number{};
constexpr Range non_negative{0.0, max_magnitude, false, false};
constexpr Range positive{0.0, max_magnitude, true, false};
constexpr Range unit_interval{0.0, 1.0, false, false};

class Context {
  public:
    Context(std::string file, fs::path base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

    [[noreturn]] void error(const std::string& path, const std::string& what) const {
        throw ParseFailure{file_ + ": " + (path.empty() ? "" : path + ": ") + what};
    }
    void warn(const std::string& path, const std::string& what) {
        warnings_.push_back(file_ + ": " + path + ": " + what);
    }

    const fs::path& base_dir() const { return base_dir_; }
    std::vector<std::string> take_warnings() { return std::move(warnings_); }

  private:
    std::string file_;
    fs::path base_dir_;
    std::vector<std::string> warnings_;
};

// Keys come from the file: one that is not a plain identifier is shown quoted and escaped, like any other value.
std::string member_path(const std::string& parent, std::string_view key) {
    const bool plain = !key.empty() && key.size() <= max_echoed_chars &&
                       std::ranges::all_of(key, [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
    const std::string shown = plain ? std::string(key) : quote_value(key);
    return parent.empty() ? shown : parent + "." + shown;
}
std::string index_path(const std::string& parent, size_t i) { return parent + "[" + std::to_string(i) + "]"; }

double read_double(Context& ctx, const json& j, const std::string& path, const Range& range) {
    // "a number", "a number >= 0", "a number in (0, 90)"
    const bool bounded = range.lo > -max_magnitude && range.hi < max_magnitude;
    const std::string text = range.text();
    const std::string expected = text.empty() ? "a number" : (bounded ? "a number in " : "a number ") + text;
    if (!j.is_number()) ctx.error(path, "expected " + expected + ", got " + describe(j));
    double v = j.get<double>();
    if (!std::isfinite(v) || std::abs(v) > max_magnitude)
        ctx.error(path, "expected a finite number of magnitude <= 1e18, got " + format_number(v));
    if (!range.contains(v)) ctx.error(path, "expected " + expected + ", got " + format_number(v));
    return v;
}

float read_float(Context& ctx, const json& j, const std::string& path, const Range& range) {
    return static_cast<float>(read_double(ctx, j, path, range));
}

uint32_t read_uint(Context& ctx, const json& j, const std::string& path, uint32_t lo, uint32_t hi,
                   std::string_view what = "an integer") {
    std::string expected =
        "expected " + std::string(what) + " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got ";
    if (!j.is_number()) ctx.error(path, expected + describe(j));
    double v = j.get<double>();
    // 3.0 is accepted: JSON writers (and people) do not always distinguish integers from floats.
    if (!std::isfinite(v) || v != std::floor(v) || v < lo || v > hi) ctx.error(path, expected + format_number(v));
    return static_cast<uint32_t>(v);
}

template <int N>
glm::vec<N, float> read_vec(Context& ctx, const json& j, const std::string& path, const Range& range) {
    if (!j.is_array() || j.size() != N)
        ctx.error(path, "expected an array of " + std::to_string(N) + " numbers, got " +
                            (j.is_array() ? std::to_string(j.size()) + " values" : describe(j)));
    glm::vec<N, float> v;
    for (int i = 0; i < N; ++i) v[i] = read_float(ctx, j[i], index_path(path, size_t(i)), range);
    return v;
}

std::string read_string(Context& ctx, const json& j, const std::string& path) {
    if (!j.is_string()) ctx.error(path, "expected a string, got " + describe(j));
    return j.get<std::string>();
}

// A unit vector from a direction field: normalized in double so that tiny but non-zero inputs survive.
glm::vec3 read_direction(Context& ctx, const json& j, const std::string& path) {
    glm::dvec3 d(read_vec<3>(ctx, j, path, any_number));
    double len = glm::length(d);
    if (!(len > 0.0) || !std::isnormal(len)) ctx.error(path, "expected a non-zero vector");
    glm::vec3 n(d / len);
    if (glm::length(n) < 0.5f) ctx.error(path, "expected a non-zero vector");  // d/len underflowed in float
    return n;
}

// A JSON object being read: tracks which keys were consumed so that the rest can be reported.
class Object {
  public:
    Object(Context& ctx, const json& j, std::string path) : ctx_(ctx), j_(j), path_(std::move(path)) {
        if (!j.is_object()) ctx.error(path_, "expected an object, got " + describe(j));
    }

    const json* get(std::string_view key) {
        used_.insert(std::string(key));
        auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    bool has(std::string_view key) const { return j_.contains(key); }
    std::string path(std::string_view key) const { return member_path(path_, key); }
    const std::string& path() const { return path_; }
    Context& ctx() { return ctx_; }

    // A key that is valid in the format but meaningless for this entry's kind: warned about, like unknown keys,
    // but with a message that says why.
    void not_applicable(std::string_view key, std::string_view why) {
        if (used_.contains(std::string(key))) return;
        used_.insert(std::string(key));
        if (has(key)) ctx_.warn(path(key), std::string(why) + " (ignored)");
    }

    void finish() {
        for (auto it = j_.begin(); it != j_.end(); ++it)
            if (!used_.contains(it.key())) ctx_.warn(path(it.key()), "unknown key (ignored)");
    }

    // Readers for optional keys: leave `out` untouched (the scene.h default) when the key is absent.
    void number(std::string_view key, float& out, const Range& range = any_number) {
        if (auto* v = get(key)) out = read_float(ctx_, *v, path(key), range);
    }
    void number(std::string_view key, std::optional<float>& out, const Range& range = any_number) {
        if (auto* v = get(key)) out = read_float(ctx_, *v, path(key), range);
    }
    void integer(std::string_view key, uint32_t& out, uint32_t lo, uint32_t hi) {
        if (auto* v = get(key)) out = read_uint(ctx_, *v, path(key), lo, hi);
    }
    template <int N>
    void vec(std::string_view key, glm::vec<N, float>& out, const Range& range = any_number) {
        if (auto* v = get(key)) out = read_vec<N>(ctx_, *v, path(key), range);
    }
    void color(std::string_view key, glm::vec3& out) { vec<3>(key, out, non_negative); }
    void color(std::string_view key, std::optional<glm::vec3>& out) {
        if (auto* v = get(key)) out = read_vec<3>(ctx_, *v, path(key), non_negative);
    }
    void direction(std::string_view key, glm::vec3& out) {
        if (auto* v = get(key)) out = read_direction(ctx_, *v, path(key));
    }

  private:
    Context& ctx_;
    const json& j_;
    std::string path_;
    std::set<std::string, std::less<>> used_;
};

// Calls fn(Object&, index) for each entry of an optional array of objects.
template <class Fn>
void for_each_entry(Object& parent, std::string_view key, Fn&& fn) {
    const json* arr = parent.get(key);
    if (!arr) return;
    std::string path = parent.path(key);
    if (!arr->is_array()) parent.ctx().error(path, "expected an array, got " + describe(*arr));
    for (size_t i = 0; i < arr->size(); ++i) {
        Object entry(parent.ctx(), (*arr)[i], index_path(path, i));
        fn(entry, i);
        entry.finish();
    }
}

bool has_extension(const fs::path& p, std::initializer_list<std::string_view> exts) {
    std::string e = p.extension().string();
    std::ranges::transform(e, e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return std::ranges::find(exts, e) != exts.end();
}

fs::path read_file_path(Object& obj, std::initializer_list<std::string_view> exts, std::string_view what) {
    std::string path = obj.path("file");
    std::string s = read_string(obj.ctx(), *obj.get("file"), path);
    if (s.empty()) obj.ctx().error(path, "expected a file name, got an empty string");
    if (std::string problem = frame_pattern_problem(s); !problem.empty())
        obj.ctx().error(path, problem + ", got " + quote_value(s));
    fs::path p(s);
    if (!has_extension(p, exts)) obj.ctx().error(path, "expected " + std::string(what) + ", got " + quote_value(s));
    // Relative to the scene file's folder, so a scene renders the same from any working directory.
    return (p.is_absolute() ? p : obj.ctx().base_dir() / p).lexically_normal();
}

void read_placement(Object& obj, Placement& out) {
    obj.number("scale", out.scale, positive);
    obj.vec<3>("translate", out.translate);
}

// A key's "frame": required, an integer in [0, max_frame].
int64_t read_frame_number(Object& key) {
    const json* f = key.get("frame");
    if (!f) key.ctx().error(key.path(), "expected a \"frame\" key");
    return read_uint(key.ctx(), *f, key.path("frame"), 0, uint32_t(max_frame));
}

// Keys in frame order; two keys of one frame are an error naming the second.
template <class Key>
void sort_keys(Object& owner, std::vector<Key>& keys) {
    std::vector<size_t> order(keys.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a].frame < keys[b].frame; });
    for (size_t i = 1; i < order.size(); ++i)
        if (keys[order[i]].frame == keys[order[i - 1]].frame)
            owner.ctx().error(index_path(owner.path("keys"), order[i]) + ".frame",
                              "frame " + std::to_string(keys[order[i]].frame) + " has two keys");
    std::vector<Key> sorted;
    for (size_t i : order) sorted.push_back(keys[i]);
    keys = std::move(sorted);
}

void read_camera_animation(Object& obj, Scene& s) {
    if (obj.has("keys") && obj.has("turntable"))
        obj.ctx().error(obj.path(), "has both \"keys\" and \"turntable\" (expected one of them)");
    for_each_entry(obj, "keys", [&](Object& k, size_t) {
        CameraKey key;
        key.frame = read_frame_number(k);
        if (auto* v = k.get("eye")) key.eye = read_vec<3>(k.ctx(), *v, k.path("eye"), any_number);
        if (auto* v = k.get("target")) key.target = read_vec<3>(k.ctx(), *v, k.path("target"), any_number);
        if (auto* v = k.get("up")) key.up = read_direction(k.ctx(), *v, k.path("up"));
        k.number("fov_y", key.fov_y_deg, Range{0.0, 180.0, true, true});
        if ((key.eye ? *key.eye : s.camera.eye) == (key.target ? *key.target : s.camera.target))
            k.ctx().error(k.path(), "the key's eye and target are the same point");
        s.camera_keys.push_back(key);
    });
    sort_keys(obj, s.camera_keys);
    if (auto* t = obj.get("turntable")) {
        Object to(obj.ctx(), *t, obj.path("turntable"));
        Turntable tt;
        to.integer("frames", tt.frames, 1, 1000000);
        to.direction("axis", tt.axis);
        if (auto* c = to.get("center")) tt.center = read_vec<3>(to.ctx(), *c, to.path("center"), any_number);
        if (auto* f = to.get("first_frame")) tt.first_frame = read_uint(to.ctx(), *f, to.path("first_frame"), 0, uint32_t(max_frame));
        to.finish();
        s.turntable = tt;
    }
}

CameraDesc read_camera(Object& obj) {
    CameraDesc c;
    obj.vec<3>("eye", c.eye);
    obj.vec<3>("target", c.target);
    obj.vec<3>("up", c.up);
    obj.number("fov_y", c.fov_y_deg, Range{0.0, 180.0, true, true});
    obj.integer("width", c.width, 1, 16384);
    obj.integer("height", c.height, 1, 16384);

    Context& ctx = obj.ctx();
    glm::dvec3 view = glm::dvec3(c.target) - glm::dvec3(c.eye);
    if (c.eye == c.target || !(glm::length(view) > 0.0))
        ctx.error(obj.path(obj.has("target") ? "target" : "eye"), "camera.eye and camera.target are the same point");
    glm::dvec3 up(c.up);
    if (!(glm::length(up) > 0.0) || !std::isnormal(glm::length(up)))
        ctx.error(obj.path("up"), "expected a non-zero vector");
    // A basis is built from cross(view, up); below this the cross product is mostly rounding noise.
    if (glm::length(glm::cross(glm::normalize(view), glm::normalize(up))) < 1e-4)
        ctx.error(obj.path("up"), "parallel to the view direction (camera.target - camera.eye)");
    return c;
}

LightDesc read_light(Object& obj) {
    LightDesc l;
    if (auto* t = obj.get("type")) {
        std::string type = read_string(obj.ctx(), *t, obj.path("type"));
        if (type == "directional") l.type = LightType::directional;
        else if (type == "spot") l.type = LightType::spot;
        else
            obj.ctx().error(obj.path("type"),
                            "unknown light type " + quote_value(type) + " (expected \"directional\" or \"spot\")");
    }
    if (l.type == LightType::spot) {
        obj.vec<3>("position", l.position);
        obj.number("cone_deg", l.cone_deg, Range{0.0, 90.0, true, true});
    } else {
        obj.not_applicable("position", "does not apply to a directional light");
        obj.not_applicable("cone_deg", "does not apply to a directional light");
    }
    obj.direction("direction", l.direction);
    obj.color("color", l.color);
    obj.number("intensity", l.intensity, non_negative);
    const bool spot = l.type == LightType::spot;
    for_each_entry(obj, "keys", [&](Object& k, size_t) {
        LightKey key;
        key.frame = read_frame_number(k);
        if (auto* v = k.get("direction")) key.direction = read_direction(k.ctx(), *v, k.path("direction"));
        if (spot) {
            if (auto* v = k.get("position")) key.position = read_vec<3>(k.ctx(), *v, k.path("position"), any_number);
        } else {
            k.not_applicable("position", "does not apply to a directional light");
        }
        if (auto* v = k.get("color")) key.color = read_vec<3>(k.ctx(), *v, k.path("color"), non_negative);
        k.number("intensity", key.intensity, non_negative);
        l.keys.push_back(key);
    });
    sort_keys(obj, l.keys);
    return l;
}

MeshDesc read_mesh(Object& obj) {
    MeshDesc m;
    bool has_file = obj.has("file"), has_shape = obj.has("shape");
    if (has_file && has_shape) obj.ctx().error(obj.path(), "has both \"file\" and \"shape\" (expected one of them)");
    if (!has_file && !has_shape) obj.ctx().error(obj.path(), "expected a \"file\" or a \"shape\" key");
    if (has_file) {
        m.kind = ShapeKind::file;
        m.file = read_file_path(obj, {".glb", ".gltf"}, "a .glb or .gltf file");
    } else {
        std::string shape = read_string(obj.ctx(), *obj.get("shape"), obj.path("shape"));
        if (shape == "plane") m.kind = ShapeKind::plane;
        else if (shape == "sphere") m.kind = ShapeKind::sphere;
        else obj.ctx().error(obj.path("shape"), "unknown shape " + quote_value(shape) + " (expected \"plane\" or \"sphere\")");
    }
    if (m.kind == ShapeKind::plane) obj.vec<2>("size", m.plane_size, positive);
    else obj.not_applicable("size", "applies to planes only");
    if (m.kind == ShapeKind::sphere) {
        obj.number("radius", m.sphere_radius, positive);
        obj.integer("subdivisions", m.sphere_subdivisions, 3, 1024);
    } else {
        obj.not_applicable("radius", "applies to spheres only");
        obj.not_applicable("subdivisions", "applies to spheres only");
    }
    obj.color("color", m.color);
    read_placement(obj, m.placement);
    return m;
}

uint32_t read_mesh_index(Object& obj, size_t mesh_count) {
    std::string path = obj.path("mesh");
    if (mesh_count == 0) obj.ctx().error(path, "the scene has no meshes to refer to");
    return read_uint(obj.ctx(), *obj.get("mesh"), path, 0, uint32_t(std::min<size_t>(mesh_count - 1, max_count)),
                     "an index into meshes");
}

// count and segments are bounded separately; their product (points, with the root) is bounded too, before
// anything is generated: 10,000,000 blades of 400 segments are within each field's limit but need ~100 GB.
uint64_t check_point_total(Object& obj, uint32_t count, uint32_t segments) {
    uint64_t points = uint64_t(count) * (uint64_t(segments) + 1);
    if (points > max_generated_points)
        obj.ctx().error(obj.path("count"), "count x (segments + 1) = " + std::to_string(count) + " x " +
                                               std::to_string(uint64_t(segments) + 1) + " = " + std::to_string(points) +
                                               " points exceeds the limit of " + std::to_string(max_generated_points));
    return points;
}

void read_material(Object& obj, HairDesc& h) {
    obj.number("thickness", h.thickness, positive);
    obj.color("diffuse", h.diffuse);
    obj.color("specular", h.specular);
    obj.number("shininess", h.shininess, non_negative);
    obj.number("shift_deg", h.shift_deg, Range{-45.0, 45.0, false, false});
    obj.color("ambient", h.ambient);
    obj.number("transparency", h.transparency, unit_interval);
}

// `generated_points` accumulates the points of the scene's generator entries, bounded like one entry's.
HairDesc read_hair(Object& obj, size_t mesh_count, uint64_t& generated_points) {
    HairDesc h;
    uint64_t points = 0;
    bool has_file = obj.has("file"), has_gen = obj.has("generator");
    if (has_file && has_gen) obj.ctx().error(obj.path(), "has both \"file\" and \"generator\" (expected one of them)");
    if (!has_file && !has_gen) obj.ctx().error(obj.path(), "expected a \"file\" or a \"generator\" key");

    if (has_file) {
        h.kind = HairSourceKind::file;
        h.file = read_file_path(obj, {".hair", ".tfx"}, "a .hair or .tfx file");
        read_placement(obj, h.placement);
    } else {
        std::string gen = read_string(obj.ctx(), *obj.get("generator"), obj.path("generator"));
        if (gen == "scalp") h.kind = HairSourceKind::scalp;
        else if (gen == "fur") h.kind = HairSourceKind::fur;
        else if (gen == "grass") h.kind = HairSourceKind::grass;
        else
            obj.ctx().error(obj.path("generator"),
                            "unknown generator " + quote_value(gen) + " (expected \"scalp\", \"fur\" or \"grass\")");
        obj.integer("seed", h.seed, 0, std::numeric_limits<uint32_t>::max());
        obj.not_applicable("scale", "applies to hair files only (generators work in world space)");
        obj.not_applicable("translate", "applies to hair files only (generators work in world space)");
    }

    switch (h.kind) {
    case HairSourceKind::file: break;
    case HairSourceKind::scalp: {
        ScalpParams& s = h.scalp;
        obj.integer("count", s.count, 1, max_count);
        obj.integer("segments", s.segments, 1, max_segments);
        obj.number("length", s.length, positive);
        obj.number("curl", s.curl, non_negative);
        obj.number("curl_period", s.curl_period, positive);
        obj.number("wave", s.wave, non_negative);
        obj.number("fall", s.fall, unit_interval);
        if (auto* sphere = obj.get("sphere")) {
            Object so(obj.ctx(), *sphere, obj.path("sphere"));
            so.vec<3>("center", s.sphere_center);
            so.number("radius", s.sphere_radius, positive);
            so.finish();
        }
        obj.number("coverage_deg", s.coverage_deg, Range{0.0, 180.0, true, false});
        if (obj.has("mesh")) s.mesh = read_mesh_index(obj, mesh_count);
        points = check_point_total(obj, s.count, s.segments);
        break;
    }
    case HairSourceKind::fur: {
        FurParams& f = h.fur;
        f.mesh = obj.has("mesh") ? read_mesh_index(obj, mesh_count) : 0;
        if (!obj.has("mesh") && mesh_count == 0)
            obj.ctx().error(obj.path("mesh"), "fur needs a mesh to grow on, and the scene has no meshes");
        obj.integer("count", f.count, 1, max_count);
        obj.integer("segments", f.segments, 1, max_segments);
        obj.number("length", f.length, positive);
        obj.number("bend", f.bend, unit_interval);
        points = check_point_total(obj, f.count, f.segments);
        break;
    }
    case HairSourceKind::grass: {
        GrassParams& g = h.grass;
        obj.integer("count", g.count, 1, max_count);
        obj.integer("segments", g.segments, 1, max_segments);
        obj.vec<2>("size", g.size, positive);
        obj.vec<3>("center", g.center);
        obj.number("height", g.height, positive);
        obj.number("height_jitter", g.height_jitter, unit_interval);
        obj.number("bend", g.bend, unit_interval);
        points = check_point_total(obj, g.count, g.segments);
        break;
    }
    }
    generated_points += points;
    if (generated_points > max_generated_points)
        obj.ctx().error(obj.path(), "the generator entries up to this one need " + std::to_string(generated_points) +
                                        " points together, more than the limit of " +
                                        std::to_string(max_generated_points));
    read_material(obj, h);
    return h;
}

Scene read_scene(Object& root) {
    Scene s;
    if (auto* cam = root.get("camera")) {
        Object co(root.ctx(), *cam, "camera");
        s.camera = read_camera(co);
        read_camera_animation(co, s);
        co.finish();
    }
    if (auto* bg = root.get("background")) {
        s.background = read_vec<4>(root.ctx(), *bg, "background", non_negative);
        if (s.background.a > 1.0f)
            root.ctx().error("background[3]", "expected a number in [0, 1], got " + format_number(s.background.a));
    }
    root.color("ambient", s.ambient);
    for_each_entry(root, "lights", [&](Object& o, size_t) { s.lights.push_back(read_light(o)); });
    if (s.lights.size() > max_lights)
        root.ctx().error("lights", std::to_string(s.lights.size()) + " lights, at most " + std::to_string(max_lights) +
                                       " are supported");
    // Meshes before hair: hair entries refer to meshes by index (nlohmann's object iteration order is by key,
    // so the order of reading is set here, not by the file).
    for_each_entry(root, "meshes", [&](Object& o, size_t) { s.meshes.push_back(read_mesh(o)); });
    uint64_t generated_points = 0;
    for_each_entry(root, "hair",
                   [&](Object& o, size_t) { s.hair.push_back(read_hair(o, s.meshes.size(), generated_points)); });
    return s;
}

// SAX handler: builds the DOM like json::parse, but keeps the byte offset of the first error, bounds the nesting
// depth, and tracks the JSON path being parsed so that a number overflow (1e400, which nlohmann refuses while
// parsing rather than producing inf) can be reported against its field like any other bad value.
class DomWithPosition : public nlohmann::detail::json_sax_dom_parser<json> {
  public:
    using Base = nlohmann::detail::json_sax_dom_parser<json>;
    explicit DomWithPosition(json& root) : Base(root, false) {}

    bool null() { value(); return Base::null(); }
    bool boolean(bool v) { value(); return Base::boolean(v); }
    bool number_integer(json::number_integer_t v) { value(); return Base::number_integer(v); }
    bool number_unsigned(json::number_unsigned_t v) { value(); return Base::number_unsigned(v); }
    bool number_float(json::number_float_t v, const json::string_t& s) { value(); return Base::number_float(v, s); }
    bool string(json::string_t& v) { value(); return Base::string(v); }
    bool binary(json::binary_t& v) { value(); return Base::binary(v); }
    bool key(json::string_t& k) {
        frames_.back().key = k;
        return Base::key(k);
    }
    bool start_object(std::size_t n) { return enter(false) && Base::start_object(n); }
    bool end_object() { frames_.pop_back(); return Base::end_object(); }
    bool start_array(std::size_t n) { return enter(true) && Base::start_array(n); }
    bool end_array() { frames_.pop_back(); return Base::end_array(); }

    bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& ex) {
        failed_ = true;
        position_ = position;
        if (ex.id == 406) {  // out_of_range.406: number overflow; the value was never delivered, so it is pending
            // Point at the number's first character rather than its last.
            if (token.size() < position) position_ = position - token.size() + 1;
            field_path_ = value_path(true);
            message_ = "expected a finite number, got " + escaped(token, max_echoed_chars);
            return false;
        }
        std::string what = ex.what();
        // "[json.exception.parse_error.101] parse error at line 1, column 4: syntax error ..." -> "syntax error ...";
        // the position prefix is dropped because it is replaced by ours.
        if (auto p = what.find("] "); p != std::string::npos) what.erase(0, p + 2);
        if (what.starts_with("parse error")) {
            if (auto p = what.find(": "); p != std::string::npos) what.erase(0, p + 2);
        }
        message_ = "malformed JSON: " + one_line(what);
        return false;
    }

    bool failed() const { return failed_; }
    std::size_t position() const { return position_; }
    const std::string& message() const { return message_; }
    const std::string& field_path() const { return field_path_; }  // empty for syntax errors

  private:
    struct Frame {
        bool array = false;
        size_t next_index = 0;  // arrays: index of the next element
        std::string key;        // objects: the last key seen
    };

    // Called at the start of every value: advances the enclosing array's index past it.
    void value() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().next_index;
    }
    bool enter(bool array) {
        value();
        if (frames_.size() >= size_t(max_json_depth)) {
            failed_ = true;
            message_ = "malformed JSON: nested deeper than " + std::to_string(max_json_depth) + " levels";
            return false;
        }
        frames_.push_back(Frame{array, 0, {}});
        return true;
    }
    // The path of the value being parsed; `pending` when its value() call has not happened yet.
    std::string value_path(bool pending) const {
        std::string path;
        for (size_t i = 0; i < frames_.size(); ++i) {
            const Frame& f = frames_[i];
            const bool last = i + 1 == frames_.size();
            if (f.array) path = index_path(path, f.next_index - (last && pending ? 0 : 1));
            else path = member_path(path, f.key);
        }
        return path.empty() ? "(top level)" : path;
    }

    std::vector<Frame> frames_;
    bool failed_ = false;
    std::size_t position_ = 0;  // 0 = unknown
    std::string message_;
    std::string field_path_;
};

struct LineColumn {
    size_t line = 1, column = 1;
};

// nlohmann's position counts characters read, so the offending byte is at position - 1.
LineColumn line_column(const std::string& text, size_t position) {
    size_t index = std::min(position > 0 ? position - 1 : 0, text.size());
    LineColumn lc;
    size_t line_start = 0;
    for (size_t i = 0; i < index; ++i)
        if (text[i] == '\n') {
            ++lc.line;
            line_start = i + 1;
        }
    lc.column = index - line_start + 1;
    return lc;
}

std::string message_name(const fs::path& p) {
    std::string name = p.filename().string();
    if (name.empty()) name = p.string();
    return name.empty() ? "scene" : escaped(name);
}

}  // namespace

Result<SceneParse> parse_scene_json(const std::string& text, const std::filesystem::path& path_for_messages) {
    const std::string name = message_name(path_for_messages);

    json root;
    DomWithPosition sax(root);
    bool ok = false;
    try {
        ok = json::sax_parse(text, &sax, json::input_format_t::json, true, false);
    } catch (const json::exception& e) {  // not expected with exceptions off in the handler; kept as a guard
        return fail(name + ": malformed JSON: " + one_line(e.what()));
    }
    if (!ok || sax.failed()) {
        std::string where;
        if (sax.position() > 0) {
            LineColumn lc = line_column(text, sax.position());
            where = "line " + std::to_string(lc.line) + ", column " + std::to_string(lc.column);
        }
        if (!sax.field_path().empty())
            return fail(name + ": " + sax.field_path() + ": " + sax.message() +
                        (where.empty() ? "" : " (" + where + ")"));
        return fail(name + ": " + (where.empty() ? "" : where + ": ") + sax.message());
    }

    std::error_code ec;
    fs::path source;
    if (!path_for_messages.empty()) {
        source = fs::absolute(path_for_messages, ec).lexically_normal();
        if (ec) source = path_for_messages.lexically_normal();
    }
    fs::path base_dir = source.empty() ? fs::current_path(ec) : source.parent_path();

    Context ctx(name, base_dir);
    try {
        if (!root.is_object()) ctx.error("", "expected a JSON object at the top level, got " + describe(root));
        Object top(ctx, root, "");
        SceneParse out;
        out.scene = read_scene(top);
        top.finish();
        out.scene.source = source;
        out.warnings = ctx.take_warnings();
        return out;
    } catch (const ParseFailure& f) {
        return fail(f.message);
    }
}

Result<SceneParse> load_scene_file(const std::filesystem::path& path) {
    // Regular files only (a FIFO would block, /dev/zero never end), and at most max_file_bytes.
    auto bytes = read_regular_file(path, max_file_bytes);
    if (!bytes) return fail(escaped(path.string()) + ": " + bytes.error().message);
    return parse_scene_json(std::string(bytes->begin(), bytes->end()), path);
}

Scene default_scene() {
    Scene s;
    s.camera.eye = {0.0f, 1.75f, 2.9f};
    s.camera.target = {0.0f, 1.2f, 0.0f};
    s.camera.up = {0.0f, 1.0f, 0.0f};
    s.camera.fov_y_deg = 35.0f;
    s.camera.width = 640;
    s.camera.height = 480;
    s.background = {0.55f, 0.62f, 0.7f, 1.0f};
    s.ambient = glm::vec3(0.08f);

    const glm::vec3 head_center{0.0f, 1.4f, 0.0f};
    const float head_radius = 0.3f;

    LightDesc key;
    key.type = LightType::spot;
    key.position = {1.2f, 3.0f, 1.6f};
    key.direction = glm::normalize(head_center - key.position);
    key.cone_deg = 25.0f;
    key.color = glm::vec3(1.0f, 0.97f, 0.92f);  // slightly warm key against a cool fill
    key.intensity = 1.8f;
    s.lights.push_back(key);

    LightDesc fill;
    fill.type = LightType::directional;
    fill.direction = glm::normalize(glm::vec3(-0.6f, -0.4f, -0.7f));  // from the front right, opposite the key
    fill.color = glm::vec3(0.85f, 0.9f, 1.0f);
    fill.intensity = 0.35f;
    s.lights.push_back(fill);

    MeshDesc ground;
    ground.kind = ShapeKind::plane;
    ground.plane_size = {24.0f, 24.0f};
    ground.color = glm::vec3(0.5f, 0.48f, 0.45f);
    s.meshes.push_back(ground);

    MeshDesc head;
    head.kind = ShapeKind::sphere;
    head.sphere_radius = head_radius;
    head.sphere_subdivisions = 48;
    head.placement.translate = head_center;
    head.color = glm::vec3(0.75f, 0.55f, 0.45f);
    s.meshes.push_back(head);

    HairDesc hair;
    hair.kind = HairSourceKind::scalp;
    hair.seed = 1;
    hair.scalp.count = 20000;
    hair.scalp.segments = 24;
    hair.scalp.length = 0.55f;
    hair.scalp.wave = 0.004f;
    hair.scalp.curl_period = 0.25f;
    hair.scalp.fall = 0.95f;
    hair.scalp.sphere_center = head_center;
    hair.scalp.sphere_radius = head_radius;
    hair.scalp.coverage_deg = 100.0f;  // the crown down to the equator; long, falling hair covers the sides
    hair.thickness = 0.0008f;
    hair.diffuse = glm::vec3(0.16f, 0.09f, 0.045f);
    hair.specular = glm::vec3(0.22f, 0.19f, 0.16f);
    hair.shininess = 60.0f;
    hair.shift_deg = 4.0f;
    hair.ambient = glm::vec3(0.03f);
    s.hair.push_back(hair);
    return s;
}

}  // namespace ff
