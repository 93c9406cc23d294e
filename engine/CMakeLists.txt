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
