# The small layer every other one uses: number text, exact seconds, XML text. Plain C++.
add_library(lifeline_common STATIC number_text.cpp seconds.cpp xml_text.cpp)
target_include_directories(lifeline_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lifeline_common PRIVATE lifeline_warnings)
