add_executable(lifeline main.cpp describe.cpp simulate.cpp)
target_link_libraries(lifeline PRIVATE lifeline_fmu_import CLI11::CLI11 spdlog::spdlog fmt::fmt
                      lifeline_warnings)
