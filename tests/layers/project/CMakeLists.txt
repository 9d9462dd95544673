# A stand-in for the project's layers: components/ (device_model), a shared layer (packet), and
# master/ (master_lib, master_app). CASE picks what master links.
cmake_minimum_required(VERSION 3.25)
project(layers_check LANGUAGES C)
include(${LIFELINE_SOURCE_DIR}/cmake/LifelineLayers.cmake)
add_subdirectory(components)
add_subdirectory(shared)
add_subdirectory(master)
if(CASE STREQUAL "allow")
  set(allowed ALLOW device_model)
endif()
lifeline_forbid_links(FROM master FORBIDDEN components ${allowed})
