# Importing FMUs, writing results, and `lifeline simulate` / `describe` on the test FMUs of
# tests/fmus (which stand in for third-party ones).
set(LIFELINE_TEST_FMUS exp_decay_fmu feedthrough_fmu discard_at_fmu error_at_fmu
                       missing_functions_fmu)
lifeline_add_test(fmu_import_test SOURCES fmu_import_test.cpp
                  LIBRARIES lifeline_fmu_import PkgConfig::LIBZIP
                  DEPENDS ${LIFELINE_TEST_FMUS})
lifeline_add_test(simulate_test SOURCES simulate_test.cpp
                  LIBRARIES lifeline_fmu_import
                  DEPENDS lifeline ${LIFELINE_TEST_FMUS})
lifeline_add_test(result_writer_test SOURCES result_writer_test.cpp
                  LIBRARIES lifeline_fmu_import lifeline_test_allocations)

# The master algorithm and the `run` / `check` commands, on the project's FMUs and the test FMUs.
lifeline_add_test(co_simulation_test SOURCES co_simulation_test.cpp
                  LIBRARIES lifeline_master lifeline_test_allocations
                  DEPENDS body_dynamics_fmu panel_logic_fmu devices_fmu ${LIFELINE_TEST_FMUS})
lifeline_add_test(run_command_test SOURCES run_command_test.cpp
                  DEPENDS lifeline ${LIFELINE_TEST_FMUS})

# Verification studies (`compare`): closed forms on the test FMUs and body_dynamics, the
# errors, and `lifeline run` on scenarios/verify_body.yaml shortened to 20 s.
lifeline_add_test(comparison_test SOURCES comparison_test.cpp
                  LIBRARIES lifeline_master lifeline_test_allocations
                  DEPENDS lifeline body_dynamics_fmu panel_logic_fmu devices_fmu
                          ${LIFELINE_TEST_FMUS})
if(TARGET body_reference_fmu)
  add_dependencies(comparison_test body_reference_fmu)
endif()

# Distributed runs over Cyclone DDS: `lifeline run --distributed` against the in-process run,
# byte for byte, lost nodes and masters, and the protocol's rejection of stale, duplicate and
# foreign samples.
lifeline_add_test(distributed_test SERIAL SOURCES distributed_test.cpp
                  LIBRARIES lifeline_master lifeline_dds lifeline_test_allocations
                  DEPENDS lifeline ${LIFELINE_TEST_FMUS})
# The step timeout: a node whose FMU hangs in doStep (tests/fmus/hang_at); a node whose FMU
# crashes (tests/fmus/crash_at).
add_dependencies(distributed_test hang_at_fmu crash_at_fmu)

# Component groups: the in-process group and one on a node process answer alike.
lifeline_add_test(component_group_test SERIAL SOURCES component_group_test.cpp
                  LIBRARIES lifeline_dds lifeline_group
                  DEPENDS lifeline ${LIFELINE_TEST_FMUS})

# Placement: components on named nodes, shared nodes, nodes started by hand, and a run across
# two network namespaces.
lifeline_add_test(placement_test SERIAL SOURCES placement_test.cpp DEPENDS lifeline ${LIFELINE_TEST_FMUS})

# Plots as SVG text: where points land, the axes' ticks, the legend's rows.
lifeline_add_test(plot_test SOURCES plot_test.cpp LIBRARIES lifeline_plot)

# docs/interfaces.md against the FMUs just built: fails with a diff when the page is out of date
# (tools/interfaces-doc regenerates it).
add_test(NAME interfaces_doc
         COMMAND ${CMAKE_SOURCE_DIR}/tools/interfaces-doc --check $<TARGET_FILE:lifeline>)
