cmake_minimum_required(VERSION 3.25)
project(lifeline VERSION 0.1.0 LANGUAGES C CXX)

# Lifeline: FMI 2.0 co-simulation of a cosmonaut's return to the ISS with a SAFER-style jetpack.
# Layers (see docs/design.md): components/<name> (model + FMI binding), components/sdk
# (the FMI glue written once), master/ (import, wiring, macro-step, recording, CLI).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LIFELINE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIFELINE_WERROR "Treat the project's warnings as errors" ON)
option(LIFELINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIFELINE_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(LIFELINE_FMU_DIR ${CMAKE_BINARY_DIR}/fmus CACHE INTERNAL "where the project's FMUs are written")

if(LIFELINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The project's own code is warning-free; third-party headers come in as SYSTEM includes.
add_library(lifeline_warnings INTERFACE)
target_compile_options(lifeline_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                                   $<$<BOOL:${LIFELINE_WERROR}>:-Werror>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string concatenation at -O2/-O3 as overlapping memcpy (a false
  # positive, GCC bug 105329).
  target_compile_options(lifeline_warnings INTERFACE -Wno-restrict)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(pugixml REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's libzip CMake config wants the zip tools installed; its pkg-config file does not.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(X11 REQUIRED)  # stereo_render's live window; libx11-dev comes with libegl-dev
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunnonlinsolfixedpoint)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(LifelineFmu)

add_subdirectory(common)
add_subdirectory(fmi)
add_subdirectory(tracker)
add_subdirectory(world)
add_subdirectory(components)
add_subdirectory(master)

if(LIFELINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(LIFELINE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# The master imports FMUs it has never seen: it builds on fmi/, common/, world/ and tracker/,
# on nothing in components/ (cmake/LifelineLayers.cmake).
include(LifelineLayers)
lifeline_forbid_links(FROM master FORBIDDEN components)
