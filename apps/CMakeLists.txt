add_executable(filiform-render render_main.cpp)
target_link_libraries(filiform-render PRIVATE ff_engine)
