add_library(devices_model STATIC script.cpp)
target_include_directories(devices_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devices_model PRIVATE lifeline_warnings)

lifeline_add_fmu(devices SOURCES fmu.cpp LIBRARIES devices_model)
