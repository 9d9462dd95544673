# The variables several components share (the panel's readings, the hands' coordinates),
# declared once from world/'s descriptions for every component that has them.
add_library(world_interface STATIC world_interface.cpp)
target_include_directories(world_interface PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(world_interface PUBLIC lifeline_sdk lifeline_world PRIVATE lifeline_warnings)
