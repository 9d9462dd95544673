add_subdirectory(sdk)
add_subdirectory(body_dynamics)
add_subdirectory(panel_logic)
add_subdirectory(devices)
