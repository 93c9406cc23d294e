// glTF loader: load_gltf takes a path, so each input is written to a file in a private temporary folder (named
// .glb when it starts with the binary magic, else .gltf) next to a valid 48-byte external buffer "b.bin", the
// triangle file "t.gltf" and a folder "d", for buffer URIs to resolve to.
#include <cstdint>
#include <cstring>

#include "fuzz_support.h"
#include "scene/gltf_loader.h"

namespace {

ff_fuzz::fs::path dir;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    dir = ff_fuzz::private_dir("fuzz_gltf");
    ff_fuzz::write_file(dir / "b.bin", ff_fuzz::triangle_bin());
    ff_fuzz::write_file(dir / "t.gltf", ff_fuzz::triangle_gltf("b.bin"));
    std::error_code ec;
    ff_fuzz::fs::create_directory(dir / "d", ec);
    ff_fuzz::check(!ec);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const ff_fuzz::fs::path input = dir / (binary ? "in.glb" : "in.gltf");
    ff_fuzz::write_file(input, data, size);
    auto meshes = ff::load_gltf(input);
    if (ff_fuzz::accepted(meshes)) {
        for (const ff::Mesh& m : *meshes) {
            if (m.positions.size() != m.normals.size() || m.indices.size() % 3 != 0) __builtin_trap();
            for (uint32_t i : m.indices)
                if (i >= m.positions.size()) __builtin_trap();
        }
    }
    // Removed so that no later input can refer to this one's bytes (each run must depend on its input only).
    ff_fuzz::check(::unlink(input.c_str()) == 0);
    return 0;
}
