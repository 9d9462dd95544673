lifeline_add_test(station_test SOURCES station_test.cpp LIBRARIES stereo_render_scene)
lifeline_add_test(glove_test SOURCES glove_test.cpp cosmonaut_test.cpp
                  LIBRARIES stereo_render_scene lifeline_test_allocations)
lifeline_add_test(renderer_test SOURCES renderer_test.cpp LIBRARIES stereo_render_model)
lifeline_add_test(render_scenario_test SOURCES render_scenario_test.cpp
                  DEPENDS lifeline stereo_render_fmu body_dynamics_fmu)
target_include_directories(render_scenario_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
lifeline_add_test(window_test SOURCES window_test.cpp LIBRARIES stereo_render_model X11::X11)
