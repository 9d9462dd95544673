add_executable(lifeline main.cpp run.cpp check.cpp describe.cpp simulate.cpp node.cpp stream.cpp)
target_link_libraries(lifeline PRIVATE lifeline_master lifeline_dds lifeline_fmu_import CLI11::CLI11
                      lifeline_tracker spdlog::spdlog fmt::fmt lifeline_warnings)
# The project's FMUs are part of what `lifeline run` needs; `describe --markdown` documents them
# in this order (docs/interfaces.md).
set(project_fmus body_dynamics body_reference panel_logic hand_dynamics devices camera_rig
                 stereo_render)
list(TRANSFORM project_fmus APPEND _fmu OUTPUT_VARIABLE project_fmu_targets)
add_dependencies(lifeline ${project_fmu_targets})
list(JOIN project_fmus "," project_fmu_list)
target_compile_definitions(lifeline PRIVATE LIFELINE_PROJECT_FMUS="${project_fmu_list}")
