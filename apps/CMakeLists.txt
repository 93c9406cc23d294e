add_executable(filiform-render render_main.cpp command_line.cpp sequence.cpp)
target_link_libraries(filiform-render PRIVATE ff_engine)

# The interactive viewer (apps/view): a window thread with its own Vulkan device for the swapchain and the
# Dear ImGui panel, and a render thread with the renderer's device
# (Debian's libimgui.a carries the GLFW and Vulkan backends, and takes stb_truetype/stb_rect_pack from
# Debian's libstb rather than embedding them, so that library is linked too).
find_library(STB_LIBRARY stb REQUIRED)
add_executable(filiform-view view/main.cpp view/viewer.cpp view/panel.cpp view/script.cpp view/render_worker.cpp
               view/controls.cpp view/display.cpp command_line.cpp sequence.cpp)
target_include_directories(filiform-view PRIVATE ${IMGUI_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(filiform-view PRIVATE ff_engine glfw ${IMGUI_LIBRARY} ${STB_LIBRARY})

# Writes a scene's full-detail geometry, materials, lights and camera for other renderers
# (tools/mitsuba_check.py): no Vulkan device needed.
add_executable(filiform-export export_main.cpp)
target_link_libraries(filiform-export PRIVATE ff_engine)
