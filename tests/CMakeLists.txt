include(GoogleTest)

# Tests run with the Khronos validation layer on; any validation message fails the test
# (engine/vk/context.cpp counts them, tests/support checks the count). That is the one variable ctest sets:
# gtest_discover_tests passes each PROPERTIES value as its own argument, so a list here would set only its first
# entry (FF_DATA_DIR, FF_BIN_DIR and FF_SOURCE_DIR once listed here never reached the tests). The folders come
# from the build instead (tests/common/test_support.h); the variables still override them when set by hand.
set(FF_TEST_ENV "FF_VALIDATION=1")

# What the three test binaries share (tests/common/test_support.h): TempDir, data_dir(), FF_REQUIRE_FILE, ...
# FF_TEST_SOURCE_DIR is where data_dir() and source_dir() start from when FF_SOURCE_DIR is not set.
add_library(ff_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/test_support.cpp)
target_include_directories(ff_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(ff_test_support PRIVATE FF_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(ff_test_support PUBLIC GTest::gtest)

# CPU-only tests: file formats, generators, BVH building. No Vulkan device needed.
file(GLOB FF_CPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpu/*.cpp)
add_executable(test_cpu ${FF_CPU_TESTS})
target_link_libraries(test_cpu PRIVATE ff_engine ff_test_support GTest::gtest_main)
gtest_discover_tests(test_cpu PROPERTIES ENVIRONMENT "${FF_TEST_ENV}" DISCOVERY_TIMEOUT 60)

# GPU tests: shader unit tests and rendered-image tests on lavapipe.
file(GLOB FF_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
add_executable(test_gpu ${FF_GPU_TESTS})
target_include_directories(test_gpu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_gpu PRIVATE ff_engine ff_test_support GTest::gtest)
gtest_discover_tests(test_gpu PROPERTIES ENVIRONMENT "${FF_TEST_ENV}" DISCOVERY_TIMEOUT 60)

# Command-line tests: bad input through the real binary (exit status, one error line, no file).
file(GLOB FF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(FF_CLI_TESTS)
  # The viewer's control table (tests/cli/test_controls.cpp, with Dear ImGui for its panel rows) and the frame
  # ranges' split over Slurm arrays (test_sequence.cpp) are built in.
  add_executable(test_cli ${FF_CLI_TESTS} ${CMAKE_SOURCE_DIR}/apps/view/controls.cpp ${CMAKE_SOURCE_DIR}/apps/sequence.cpp)
  target_include_directories(test_cli PRIVATE ${CMAKE_SOURCE_DIR}/apps ${IMGUI_INCLUDE_DIR})
  target_link_libraries(test_cli PRIVATE ff_engine ff_test_support GTest::gtest_main ${IMGUI_LIBRARY} ${STB_LIBRARY})
  add_dependencies(test_cli filiform-render filiform-export)
  add_dependencies(test_cli filiform-view)  # tests/cli/test_viewer.cpp runs it under xvfb-run
  gtest_discover_tests(test_cli PROPERTIES ENVIRONMENT "${FF_TEST_ENV}" DISCOVERY_TIMEOUT 60)
endif()

# A real Slurm job array on this machine (tests/slurm/slurm_array.sh): munged, slurmctld and slurmd from a generated
# configuration, 4 tasks of tools/render-array.sbatch over 12 frames, each output equal to the frame rendered alone.
add_test(NAME SlurmArray COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/slurm_array.sh ${CMAKE_BINARY_DIR})
set_tests_properties(SlurmArray PROPERTIES ENVIRONMENT "FF_VALIDATION=1" TIMEOUT 400 FAIL_REGULAR_EXPRESSION "FAIL:")

# Smoke configuration of the speed-against-accuracy bench (tools/bench_methods.py): a 64x48 scene, a few
# methods, a 16-spp reference; checks the CSV's columns and that the reference converges. Seconds.
add_test(NAME BenchSmoke
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench_methods.py --smoke --build ${CMAKE_BINARY_DIR}
          --out ${CMAKE_BINARY_DIR}/bench_smoke)
set_tests_properties(BenchSmoke PROPERTIES ENVIRONMENT "FF_VALIDATION=1" TIMEOUT 300)
