# The SDK: declaration table, instance and state machine, state serialisation, XML writer.
add_library(lifeline_sdk STATIC ports.cpp instance.cpp model_description.cpp)
target_include_directories(lifeline_sdk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_sdk PUBLIC lifeline_fmi2 PRIVATE lifeline_common lifeline_warnings)

# The exported fmi2* functions: linked into each FMU library only.
add_library(lifeline_sdk_fmi2 OBJECT fmi2_functions.cpp)
target_link_libraries(lifeline_sdk_fmi2 PRIVATE lifeline_sdk lifeline_warnings)
target_compile_definitions(lifeline_sdk_fmi2 PRIVATE LIFELINE_FMI2_EXPORT)
