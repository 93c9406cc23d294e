cmake_minimum_required(VERSION 3.25)

# FF_FUZZ=ON: a separate configuration that builds only the libFuzzer targets (tests/fuzz) with clang; no
# shaders, Vulkan, apps or GTest. Debian 12's default clang (14) cannot compile <expected> from libstdc++ 12,
# so when no compiler is named a newer clang (Debian 12 ships clang-19) is picked here, before project().
option(FF_FUZZ "Build only the libFuzzer targets in tests/fuzz (needs clang 16 or newer)" OFF)
if(FF_FUZZ AND NOT DEFINED CMAKE_CXX_COMPILER AND NOT DEFINED ENV{CXX})
  find_program(FF_FUZZ_CLANGXX NAMES clang++-19 clang++-18 clang++-17 clang++-16 clang++)
  find_program(FF_FUZZ_CLANG NAMES clang-19 clang-18 clang-17 clang-16 clang)
  if(FF_FUZZ_CLANGXX AND FF_FUZZ_CLANG)
    set(CMAKE_CXX_COMPILER ${FF_FUZZ_CLANGXX})
    set(CMAKE_C_COMPILER ${FF_FUZZ_CLANG})
  endif()
endif()

project(filiform LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT FF_FUZZ)  # the fuzz targets set their own -O1 -g
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

include(third_party/dependencies.cmake)

if(FF_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
