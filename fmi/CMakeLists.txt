# The FMI 2.0 declarations (fmi2.h) and the names both sides spell (fmi2_names.h): used alike by
# the exporter (components/sdk) and the importer (master/), so neither includes the other.
add_library(lifeline_fmi2 INTERFACE)
target_include_directories(lifeline_fmi2 INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
