add_executable(filiform-render render_main.cpp command_line.cpp)
target_link_libraries(filiform-render PRIVATE ff_engine)

# The interactive viewer: GLFW window, Vulkan swapchain on the engine's context, Dear ImGui panel
# (Debian's libimgui.a carries the GLFW and Vulkan backends, and takes stb_truetype/stb_rect_pack from
# Debian's libstb rather than embedding them, so that library is linked too).
find_library(STB_LIBRARY stb REQUIRED)
add_executable(filiform-view view_main.cpp command_line.cpp)
target_include_directories(filiform-view PRIVATE ${IMGUI_INCLUDE_DIR})
target_link_libraries(filiform-view PRIVATE ff_engine glfw ${IMGUI_LIBRARY} ${STB_LIBRARY})

# Writes a scene's full-detail geometry, materials, lights and camera for other renderers
# (tools/mitsuba_check.py): no Vulkan device needed.
add_executable(filiform-export export_main.cpp)
target_link_libraries(filiform-export PRIVATE ff_engine)
