# Building FMUs: a shared library exporting only the fmi2* functions, its modelDescription.xml
# and the zip archive <id>.fmu in LIFELINE_FMU_DIR.
set(LIFELINE_SDK_DIR ${CMAKE_CURRENT_LIST_DIR}/../components/sdk)

# The part every FMU shares: hidden symbols, the linker version script, staging and zipping.
function(_lifeline_fmu_library id)
  set(staging ${CMAKE_BINARY_DIR}/fmu_staging/${id})
  set_target_properties(${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id}
    LIBRARY_OUTPUT_DIRECTORY ${staging}/binaries/linux64)
  target_link_options(${id} PRIVATE -Wl,--version-script=${LIFELINE_SDK_DIR}/fmi2_exports.map)
  if(NOT LIFELINE_SANITIZE)
    # The sanitizer runtimes come from the importing executable, so only check when plain.
    target_link_options(${id} PRIVATE -Wl,--no-undefined)
  endif()
endfunction()

function(_lifeline_fmu_archive id)
  set(staging ${CMAKE_BINARY_DIR}/fmu_staging/${id})
  set(fmu ${LIFELINE_FMU_DIR}/${id}.fmu)
  add_custom_command(OUTPUT ${fmu}
    ${ARGN}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LIFELINE_FMU_DIR}
    COMMAND ${CMAKE_COMMAND} -E rm -f ${fmu}
    COMMAND ${CMAKE_COMMAND} -E chdir ${staging}
            ${CMAKE_COMMAND} -E tar cf ${fmu} --format=zip modelDescription.xml binaries
    DEPENDS ${id}
    COMMENT "Packing ${id}.fmu"
    VERBATIM)
  add_custom_target(${id}_fmu ALL DEPENDS ${fmu})
endfunction()

# lifeline_add_fmu(<id> SOURCES <binding sources> [LIBRARIES <model libraries>])
# A component built with the SDK: its modelDescription.xml is generated from its declaration
# by a small program linked from the same binding, so the XML can never drift from the code.
function(lifeline_add_fmu id)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${id}_binding OBJECT ${ARG_SOURCES})
  target_link_libraries(${id}_binding PUBLIC lifeline_sdk ${ARG_LIBRARIES} PRIVATE lifeline_warnings)

  add_library(${id} MODULE $<TARGET_OBJECTS:${id}_binding> $<TARGET_OBJECTS:lifeline_sdk_fmi2>)
  target_link_libraries(${id} PRIVATE lifeline_sdk ${ARG_LIBRARIES})
  _lifeline_fmu_library(${id})

  add_executable(${id}_model_description ${LIFELINE_SDK_DIR}/model_description_main.cpp
                 $<TARGET_OBJECTS:${id}_binding>)
  target_link_libraries(${id}_model_description PRIVATE lifeline_sdk ${ARG_LIBRARIES}
                        lifeline_warnings)
  set_target_properties(${id}_model_description PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fmu_staging/tools)

  set(staging ${CMAKE_BINARY_DIR}/fmu_staging/${id})
  _lifeline_fmu_archive(${id}
    COMMAND ${id}_model_description ${staging}/modelDescription.xml
    DEPENDS ${id}_model_description)
endfunction()

# lifeline_add_raw_fmu(<id> SOURCES <C sources> XML <modelDescription.xml>)
# An FMU written directly against fmi2.h with a hand-written modelDescription.xml, the way a
# third-party tool would ship one (used by the tests to stand for foreign FMUs).
function(lifeline_add_raw_fmu id)
  cmake_parse_arguments(ARG "" "XML" "SOURCES" ${ARGN})
  add_library(${id} MODULE ${ARG_SOURCES})
  target_link_libraries(${id} PRIVATE lifeline_fmi2 lifeline_warnings)  # fmi2.h alone
  target_compile_definitions(${id} PRIVATE LIFELINE_FMI2_EXPORT)
  _lifeline_fmu_library(${id})
  set(staging ${CMAKE_BINARY_DIR}/fmu_staging/${id})
  _lifeline_fmu_archive(${id}
    COMMAND ${CMAKE_COMMAND} -E copy ${ARG_XML} ${staging}/modelDescription.xml
    DEPENDS ${ARG_XML})
endfunction()
