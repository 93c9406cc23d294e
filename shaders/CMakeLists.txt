# Every shader is compiled to SPIR-V at build time; a broken shader fails the build, not a frame.
# The target env is Vulkan 1.3 (SPIR-V 1.6): ray-query shaders need SPIR-V 1.4 or later, and
# glslang's default target would silently produce SPIR-V 1.0. No -gVS: glslang 12 emits invalid debug
# info for arrays sized by specialization constants (resolve.comp).
set(FF_SHADER_OUT ${CMAKE_BINARY_DIR}/shaders CACHE INTERNAL "")
file(MAKE_DIRECTORY ${FF_SHADER_OUT})

function(ff_compile_shaders out_var)
  set(outputs)
  foreach(src ${ARGN})
    get_filename_component(name ${src} NAME)
    set(spv ${FF_SHADER_OUT}/${name}.spv)
    set(dep ${FF_SHADER_OUT}/${name}.d)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.3
              -I${CMAKE_SOURCE_DIR}/shaders/include -I${CMAKE_SOURCE_DIR}/shaders
              --depfile ${dep} -o ${spv} ${src}
      DEPENDS ${src}
      DEPFILE ${dep}
      COMMENT "glslang ${name}"
      VERBATIM)
    list(APPEND outputs ${spv})
  endforeach()
  set(${out_var} ${outputs} PARENT_SCOPE)
endfunction()

file(GLOB FF_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.comp)
ff_compile_shaders(FF_SPV ${FF_SHADER_SOURCES})
add_custom_target(ff_shaders ALL DEPENDS ${FF_SPV})
set_property(GLOBAL PROPERTY FF_SPV_FILES ${FF_SPV})
