# Importing FMUs (any FMI 2.0 co-simulation FMU) and writing results.
add_library(lifeline_fmu_import STATIC fmu.cpp model_description.cpp result_writer.cpp)
target_include_directories(lifeline_fmu_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_fmu_import PUBLIC lifeline_fmi2 lifeline_common
                      PRIVATE pugixml::pugixml PkgConfig::LIBZIP ${CMAKE_DL_LIBS} lifeline_warnings)

# Distributed runs: node processes over Cyclone DDS.
add_subdirectory(dds)

# Scenario files.
add_library(lifeline_scenario STATIC scenario.cpp)
target_include_directories(lifeline_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The drill's script is checked by the operator's own parser (components/devices/script.h).
target_link_libraries(lifeline_scenario PRIVATE yaml-cpp devices_model lifeline_common lifeline_warnings)

# The master algorithm: wiring, macro-step, drill scoring, verification studies.
add_library(lifeline_master STATIC wiring.cpp co_simulation.cpp drill_report.cpp comparison.cpp)
target_include_directories(lifeline_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_master PUBLIC lifeline_fmu_import lifeline_scenario
                      PRIVATE lifeline_dds lifeline_warnings)

add_subdirectory(cli)
