# The trainee's view. The scene's geometry is plain C++ (meshes, no OpenGL) so that tests can
# check it without a GPU; the renderer draws it through EGL and OpenGL 4.5 (glvnd), and the
# FMU binds the renderer to its variables (docs/interfaces.md). The hands and the panel are
# drawn from the same tables hand_dynamics simulates (world/hand.h, world/panel.h).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)

add_library(stereo_render_scene STATIC
  primitives.cpp
  station.cpp
  station_primitives.cpp
  earth.cpp
  cosmonaut.cpp
  glove.cpp
  stereo_camera.cpp)
target_include_directories(stereo_render_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stereo_render_scene PUBLIC Eigen3::Eigen lifeline_world
                      PRIVATE lifeline_warnings)

add_library(stereo_render_model STATIC gl_context.cpp renderer.cpp frame_output.cpp
                                        frame_pipeline.cpp)
target_include_directories(stereo_render_model SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(stereo_render_model PUBLIC stereo_render_scene OpenGL::OpenGL OpenGL::EGL
                      Threads::Threads PRIVATE X11::X11 lifeline_warnings)

lifeline_add_fmu(stereo_render SOURCES fmu.cpp LIBRARIES stereo_render_model world_interface)
