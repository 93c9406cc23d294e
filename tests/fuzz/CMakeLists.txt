# libFuzzer targets for the input readers (FF_FUZZ=ON only; see tools/fuzz.sh).
# The CPU-only engine sources the readers need are compiled again here with coverage instrumentation and
# ASan + UBSan; nothing else of the engine (Vulkan, OpenImageIO, shaders) is built.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FF_FUZZ needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. "
                      "Configure with -DCMAKE_CXX_COMPILER=clang++-19 -DCMAKE_C_COMPILER=clang-19.")
endif()

# The engine's Result<T> is std::expected. libstdc++ 12 offers it only to compilers that report C++20 concepts
# in full (__cpp_concepts >= 202002L), which clang 14 (Debian 12's default clang++) does not.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-std=c++2b")
check_cxx_source_compiles([=[
#include <expected>
std::expected<int, int> f() { return 1; }
int main() { return *f() - 1; }
]=] FF_FUZZ_HAS_STD_EXPECTED)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT FF_FUZZ_HAS_STD_EXPECTED)
  message(FATAL_ERROR "${CMAKE_CXX_COMPILER} (clang ${CMAKE_CXX_COMPILER_VERSION}) cannot use std::expected "
                      "from this C++ library; clang 14 cannot. Use clang 16 or newer: on Debian 12, "
                      "apt-get install clang-19 libclang-rt-19-dev (third_party/setup.sh does) and configure "
                      "with -DCMAKE_CXX_COMPILER=clang++-19 -DCMAKE_C_COMPILER=clang-19.")
endif()

set(FF_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -O1)
set(FF_FUZZ_LINK_FLAGS -fsanitize=fuzzer,address,undefined)

set(FF_SRC ${CMAKE_SOURCE_DIR}/engine)
add_library(ff_fuzz_engine STATIC
  ${FF_SRC}/scene/animation.cpp
  ${FF_SRC}/scene/generators.cpp
  ${FF_SRC}/scene/gltf_loader.cpp
  ${FF_SRC}/scene/hair_file.cpp
  ${FF_SRC}/scene/scene.cpp
  ${FF_SRC}/scene/scene_geometry.cpp
  ${FF_SRC}/scene/shapes.cpp
  ${FF_SRC}/scene/tfx_file.cpp
  ${FF_SRC}/io/file_read.cpp)
target_include_directories(ff_fuzz_engine PUBLIC ${FF_SRC})
target_compile_definitions(ff_fuzz_engine PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
target_compile_options(ff_fuzz_engine PUBLIC ${FF_FUZZ_COMPILE_FLAGS})
# tinygltf: by default its implementation is compiled here with the same instrumentation (tinygltf_impl.cpp), so
# that the glTF target is guided by coverage inside tinygltf too; OFF links Debian's libtinygltf.so instead.
option(FF_FUZZ_TINYGLTF_SOURCE "Compile tinygltf's implementation into the fuzz targets" ON)
if(FF_FUZZ_TINYGLTF_SOURCE)
  find_path(FF_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
  find_library(FF_STB_LIBRARY stb REQUIRED)
  add_library(ff_fuzz_tinygltf STATIC tinygltf_impl.cpp)
  target_include_directories(ff_fuzz_tinygltf PRIVATE ${FF_STB_INCLUDE_DIR})
  target_compile_options(ff_fuzz_tinygltf PRIVATE ${FF_FUZZ_COMPILE_FLAGS} -w)
  target_link_libraries(ff_fuzz_tinygltf PUBLIC nlohmann_json::nlohmann_json ${FF_STB_LIBRARY})
  get_target_property(FF_TINYGLTF_INCLUDES TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(ff_fuzz_tinygltf PUBLIC ${FF_TINYGLTF_INCLUDES})
  set(FF_FUZZ_TINYGLTF ff_fuzz_tinygltf)
else()
  set(FF_FUZZ_TINYGLTF TinyGLTF::TinyGLTF)
endif()
target_link_libraries(ff_fuzz_engine PUBLIC glm::glm nlohmann_json::nlohmann_json ${FF_FUZZ_TINYGLTF})

foreach(target fuzz_hair fuzz_tfx fuzz_scene fuzz_gltf fuzz_options)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ff_fuzz_engine)
  target_link_options(${target} PRIVATE ${FF_FUZZ_LINK_FLAGS})
endforeach()

# The apps' option parser (apps/command_line.cpp) and the settings' table (engine/render/options.cpp): no device.
target_sources(fuzz_options PRIVATE ${CMAKE_SOURCE_DIR}/apps/command_line.cpp ${CMAKE_SOURCE_DIR}/apps/sequence.cpp
               ${FF_SRC}/render/options.cpp)
target_include_directories(fuzz_options PRIVATE ${CMAKE_SOURCE_DIR}/apps ${CMAKE_SOURCE_DIR}/shaders/include)
