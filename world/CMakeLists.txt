# What the components share about the world they simulate, draw and operate: the hands (their
# table, tree, kinematics and collision capsules) and the panel (its layout and the readings'
# names). Plain C++ and Eigen, no FMI: below every component, and below the master.
add_library(lifeline_world STATIC hand.cpp hand_model.cpp kinematics.cpp panel.cpp)
target_include_directories(lifeline_world PUBLIC ${PROJECT_SOURCE_DIR})  # "world/hand.h"
target_link_libraries(lifeline_world PUBLIC Eigen3::Eigen PRIVATE lifeline_common lifeline_warnings)
