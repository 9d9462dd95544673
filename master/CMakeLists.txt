# Importing FMUs (any FMI 2.0 co-simulation FMU) and writing results.
add_library(lifeline_fmu_import STATIC fmu.cpp model_description.cpp result_writer.cpp)
target_include_directories(lifeline_fmu_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_fmu_import PUBLIC lifeline_fmi2 lifeline_common
                      PRIVATE pugixml::pugixml PkgConfig::LIBZIP ${CMAKE_DL_LIBS} lifeline_warnings)

# Component groups: the members one host steps together. The in-process part of a run is one,
# and a node process hosts the same for the components placed on it.
add_library(lifeline_group STATIC local_group.cpp)
target_include_directories(lifeline_group PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_group PUBLIC lifeline_fmu_import PRIVATE lifeline_warnings)

# Distributed runs: node processes over Cyclone DDS.
add_subdirectory(dds)

# Scenario files.
add_library(lifeline_scenario STATIC scenario.cpp)
target_include_directories(lifeline_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_scenario PRIVATE yaml-cpp lifeline_common lifeline_warnings)

# Plots as SVG text (presentation only: no simulation in it).
add_library(lifeline_plot STATIC plot.cpp)
target_include_directories(lifeline_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_plot PRIVATE lifeline_common lifeline_warnings)

# The master algorithm: wiring, the step loop and its observers, drill scoring, verification
# studies, and the whole run of a scenario (run.h) that the CLI, tests and benchmarks call.
add_library(lifeline_master STATIC wiring.cpp co_simulation.cpp run_observers.cpp
                                   drill_report.cpp comparison.cpp run.cpp)
target_include_directories(lifeline_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_master PUBLIC lifeline_fmu_import lifeline_group lifeline_scenario
                      spdlog::spdlog PRIVATE lifeline_common lifeline_dds lifeline_plot lifeline_warnings)

add_subdirectory(cli)
