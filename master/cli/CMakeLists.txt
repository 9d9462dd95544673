add_executable(lifeline main.cpp run.cpp check.cpp run_setup.cpp describe.cpp simulate.cpp node.cpp
                        stream.cpp)
target_link_libraries(lifeline PRIVATE lifeline_master lifeline_dds lifeline_fmu_import CLI11::CLI11
                      lifeline_tracker spdlog::spdlog fmt::fmt lifeline_warnings)
# The project's FMUs are part of what `lifeline run` needs.
add_dependencies(lifeline body_dynamics_fmu panel_logic_fmu devices_fmu body_reference_fmu
                 hand_dynamics_fmu stereo_render_fmu camera_rig_fmu)
