# Benchmarks (Google Benchmark). Speed is measured here, never asserted in tests; report
# ratios taken in one run (the machines are shared and noisy).
add_executable(macro_step_bench macro_step_bench.cpp)
target_link_libraries(macro_step_bench PRIVATE benchmark::benchmark lifeline_master
                      body_dynamics_model lifeline_warnings)
target_compile_definitions(macro_step_bench PRIVATE
  LIFELINE_FMU_DIR="${LIFELINE_FMU_DIR}" LIFELINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(macro_step_bench body_dynamics_fmu panel_logic_fmu devices_fmu)

# The CVODE reference body against the fast one (cost per simulated second).
add_executable(body_reference_bench body_reference_bench.cpp)
target_link_libraries(body_reference_bench PRIVATE benchmark::benchmark body_reference_model
                      body_dynamics_model panel_logic_model lifeline_warnings)
target_include_directories(body_reference_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)

# A distributed macro-step (1 to 5 nodes) against a bare DDS round trip (ddsperf ping-pong) on
# the same loopback configuration. A plain program (its own percentiles), not in ctest.
add_executable(dds_round_trip_bench dds_round_trip_bench.cpp)
target_link_libraries(dds_round_trip_bench PRIVATE lifeline_master lifeline_dds lifeline_warnings)
target_compile_definitions(dds_round_trip_bench PRIVATE LIFELINE_FMU_DIR="${LIFELINE_FMU_DIR}"
                           LIFELINE_EXE="$<TARGET_FILE:lifeline>")
add_dependencies(dds_round_trip_bench lifeline feedthrough_fmu)
add_subdirectory(hand_engines)  # the hand against MuJoCo and Bullet, when both are installed

# Stereo frame time (render and read-back) of the trainee's view at the CV1's panel size and
# render target; bench/render_bench.sh runs it on the CPU (llvmpipe) and on a GPU if present.
add_executable(stereo_render_bench stereo_render_bench.cpp)
target_link_libraries(stereo_render_bench PRIVATE stereo_render_model lifeline_warnings)
