file(GLOB FF_ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(ff_engine STATIC ${FF_ENGINE_SOURCES})
target_include_directories(ff_engine PUBLIC ${CMAKE_SOURCE_DIR}/engine ${CMAKE_SOURCE_DIR}/shaders/include)
target_compile_definitions(ff_engine PUBLIC
  FF_SHADER_DIR="${FF_SHADER_OUT}"
  GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
target_link_libraries(ff_engine PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
  TinyGLTF::TinyGLTF ff_oiio Threads::Threads)
add_dependencies(ff_engine ff_shaders)

# Every pass's shader interface (bindings, push constants) against its compiled SPIR-V, at build time: a binding
# or push constant that C++ and GLSL declare differently fails the build (shaders/check/check_shaders.cpp).
add_executable(ff_check_shaders ${CMAKE_SOURCE_DIR}/shaders/check/check_shaders.cpp)
target_link_libraries(ff_check_shaders PRIVATE ff_engine)
get_property(FF_SPV_FILES GLOBAL PROPERTY FF_SPV_FILES)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/shaders/interfaces.checked
  COMMAND ff_check_shaders
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/shaders/interfaces.checked
  DEPENDS ff_check_shaders ${FF_SPV_FILES}
  COMMENT "checking the shaders' interfaces against their SPIR-V"
  VERBATIM)
add_custom_target(ff_check_shader_interfaces ALL DEPENDS ${CMAKE_BINARY_DIR}/shaders/interfaces.checked)
