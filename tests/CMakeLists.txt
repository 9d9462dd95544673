# lifeline_add_test(<name> [SERIAL] SOURCES ... [LIBRARIES ...]): one GoogleTest executable.
# SERIAL: its tests run alone (ctest RUN_SERIAL): those that start node processes and time
# their liveliness must not compete for the cores with other tests.
# Tests find the project's FMUs in LIFELINE_FMU_DIR and its binaries in LIFELINE_BIN_DIR.
function(lifeline_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock ${ARG_LIBRARIES}
                        lifeline_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common)
  target_compile_definitions(${name} PRIVATE
    LIFELINE_FMU_DIR="${LIFELINE_FMU_DIR}"
    LIFELINE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    LIFELINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
  if(ARG_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Allocation counting for tests of per-step paths (replaces the global operator new).
add_library(lifeline_test_allocations STATIC common/allocation_counter.cpp)
target_include_directories(lifeline_test_allocations PUBLIC common)
target_link_libraries(lifeline_test_allocations PRIVATE lifeline_warnings)

foreach(area common world sdk tracker body_dynamics panel_logic devices hand_dynamics
             stereo_render camera_rig master fmus scenarios layers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
