// tinygltf's implementation, compiled from Debian's installed header (libtinygltf-dev, the same version as the
// libtinygltf.so the renderer links) into the fuzz build, so that the fuzzer sees coverage inside tinygltf's
// JSON-to-model conversion and ASan checks its memory accesses. Same defaults as Debian's build: stb_image for
// images (the loader skips images; libstb provides the symbols) and nlohmann JSON.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
