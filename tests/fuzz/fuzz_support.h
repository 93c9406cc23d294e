// Helpers shared by the fuzz targets: a private temporary folder, writing files into it, and tiny valid input
// files (a .hair, a .tfx, a one-triangle glTF with its buffer, the same as a .glb) for references to resolve to.
// Everything here fails with __builtin_trap: a broken harness must not look like a clean run.
#pragma once

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "core/result.h"

namespace ff_fuzz {

namespace fs = std::filesystem;

inline void check(bool ok) {
    if (!ok) __builtin_trap();
}

// Properties of every error a reader returns (engine/core/text.h): one line a person reads in a terminal, so no
// C0 control character, DEL or UTF-8-encoded C1 control, and short. With FF_FUZZ_EXPECT_ERROR set in the
// environment (tools/fuzz.sh sets it for the regression files) an input that is accepted is a failure too.
inline void check_message(const ff::Error& e) {
    const std::string& m = e.message;
    check(!m.empty() && m.size() <= 2000);
    for (size_t i = 0; i < m.size(); ++i) {
        const auto c = static_cast<unsigned char>(m[i]);
        check(c >= 0x20 && c != 0x7f);
        if (c == 0xc2 && i + 1 < m.size()) {
            const auto n = static_cast<unsigned char>(m[i + 1]);
            check(n < 0x80 || n > 0x9f);
        }
    }
}
inline bool expect_error() {
    static const bool on = [] {
        const char* v = std::getenv("FF_FUZZ_EXPECT_ERROR");
        return v && *v && std::strcmp(v, "0") != 0;
    }();
    return on;
}
// FF_FUZZ_VERBOSE set: each reader call's outcome goes to stderr (to see what a seed or reproducer does);
// otherwise the targets print nothing.
inline bool verbose() {
    static const bool on = [] {
        const char* v = std::getenv("FF_FUZZ_VERBOSE");
        return v && *v && std::strcmp(v, "0") != 0;
    }();
    return on;
}
// The result of one reader call: its error checked, or (when errors are expected) its success refused.
template <class T>
bool accepted(const ff::Result<T>& r) {
    if (verbose()) std::fprintf(stderr, "  -> %s\n", r ? "accepted" : r.error().message.c_str());
    if (!r) {
        check_message(r.error());
        return false;
    }
    check(!expect_error());
    return true;
}

// A fresh folder of our own under $TMPDIR (or /tmp), as an absolute, normalized path, named
// "ff_<tag>_p<pid>_XXXXXX". libFuzzer ends a process with _Exit, so no exit handler or static destructor can
// remove it; instead each start removes the folders of this tag whose process no longer runs.
inline fs::path private_dir(const char* tag) {
    std::error_code ec;
    fs::path base = fs::temp_directory_path(ec);
    if (ec) base = "/tmp";
    const std::string prefix = std::string("ff_") + tag + "_p";
    for (fs::directory_iterator it(base, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
        if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) {
            std::error_code ignored;
            fs::remove_all(it->path(), ignored);
        }
    }
    std::string templ = (base / (prefix + std::to_string(::getpid()) + "_XXXXXX")).string();
    check(::mkdtemp(templ.data()) != nullptr);
    fs::path dir = fs::canonical(templ, ec);
    check(!ec);
    return dir;
}

inline void write_file(const fs::path& path, const void* data, size_t size) {
    int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    check(fd >= 0);
    const auto* p = static_cast<const char*>(data);
    while (size > 0) {
        ssize_t n = ::write(fd, p, size);
        check(n > 0);
        p += n;
        size -= size_t(n);
    }
    check(::close(fd) == 0);
}
inline void write_file(const fs::path& path, std::string_view bytes) { write_file(path, bytes.data(), bytes.size()); }

// Little-endian byte building.
inline void put_u32(std::string& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(char(v >> (8 * i)));
}
inline void put_u16(std::string& out, uint16_t v) {
    out.push_back(char(v));
    out.push_back(char(v >> 8));
}
inline void put_f32(std::string& out, float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    put_u32(out, u);
}

// Two hairs of 2 and 3 points with the segments and thickness arrays (flags = segments | points | thickness).
inline std::string tiny_hair() {
    std::string h = "HAIR";
    put_u32(h, 2);               // hair_count
    put_u32(h, 5);               // point_count
    put_u32(h, 1u | 2u | 4u);    // flags
    put_u32(h, 1);               // default_segments
    put_f32(h, 0.01f);           // default_thickness
    put_f32(h, 0.0f);            // default_transparency
    for (int c = 0; c < 3; ++c) put_f32(h, 0.5f);
    h.resize(128, '\0');         // info
    put_u16(h, 1);
    put_u16(h, 2);
    const float pts[5][3] = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 0.5f, 0}, {1, 1, 0}};
    for (const auto& p : pts)
        for (float v : p) put_f32(h, v);
    for (int i = 0; i < 5; ++i) put_f32(h, 0.02f);
    return h;
}

// TressFX 4.0: 2 strands of 2 vertices (float4 positions right after the 160-byte header), strand thickness.
inline std::string tiny_tfx() {
    std::string t;
    put_f32(t, 4.0f);
    put_u32(t, 2);    // numHairStrands
    put_u32(t, 2);    // numVerticesPerStrand
    put_u32(t, 160);  // offsetVertexPosition
    put_u32(t, 0);    // offsetStrandUV
    put_u32(t, 0);    // offsetVertexUV
    put_u32(t, 160 + 4 * 16);  // offsetStrandThickness
    put_u32(t, 0);    // offsetVertexColor
    t.resize(160, '\0');
    const float pts[4][4] = {{0, 0, 0, 1}, {0, 1, 0, 0}, {1, 0, 0, 1}, {1, 1, 0, 0}};
    for (const auto& p : pts)
        for (float v : p) put_f32(t, v);
    put_f32(t, 0.01f);
    put_f32(t, 0.02f);
    return t;
}

// 48 bytes: the triangle (0,0,0) (1,0,0) (0,1,0) as float3, then its indices 0, 1, 2 as uint32.
inline std::string triangle_bin() {
    std::string b;
    const float pts[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float v : pts) put_f32(b, v);
    for (uint32_t i = 0; i < 3; ++i) put_u32(b, i);
    return b;
}

// glTF JSON drawing that triangle from buffer 0; `buffer` is the buffers[0] object.
inline std::string triangle_json(const std::string& buffer) {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
           R"({"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}],)"
           R"("bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],)"
           R"("buffers":[)" + buffer + "]}";
}

inline std::string triangle_gltf(const std::string& uri) {
    return triangle_json(R"({"uri":")" + uri + R"(","byteLength":48})");
}

// The same triangle as a .glb: a JSON chunk and a BIN chunk holding the 48 bytes.
inline std::string triangle_glb() {
    std::string json = triangle_json(R"({"byteLength":48})");
    while (json.size() % 4) json += ' ';
    const std::string bin = triangle_bin();
    std::string g = "glTF";
    put_u32(g, 2);
    put_u32(g, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    put_u32(g, uint32_t(json.size()));
    g += "JSON";
    g += json;
    put_u32(g, uint32_t(bin.size()));
    g += std::string("BIN\0", 4);
    g += bin;
    return g;
}

}  // namespace ff_fuzz
