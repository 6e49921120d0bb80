cmake_minimum_required(VERSION 3.25)
project(faceanim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FACEANIM_WERROR "Treat warnings as errors" ON)
option(FACEANIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACEANIM_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(FACEANIM_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FaceanimWarnings)

# Where the bundled data lives; the binary also looks next to itself and in
# FACEANIM_DATA_DIR at run time (see lib/core/paths.h).
set(FACEANIM_SOURCE_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FACEANIM_SOURCE_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

enable_testing()

if(FACEANIM_FUZZ)
  # The fuzz build is a clang build of the readers of user files and their fuzz targets
  # only: the text front end, the face and OBJ loaders (lib/face), and in tests/fuzz the
  # letter and expression readers of lib/anim and the scene reader of lib/render, each
  # without the rest of its library. No GoogleTest here: the libraries' unit tests are
  # declared as object libraries that nothing builds.
  function(faceanim_add_test name)
    cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
    add_library(${name} OBJECT EXCLUDE_FROM_ALL ${ARG_UNPARSED_ARGUMENTS})
  endfunction()
  include(FaceanimDependencies)
  add_subdirectory(lib/core)
  add_subdirectory(lib/text)
  add_subdirectory(lib/face)
  add_subdirectory(tests/fuzz)
  return()
endif()

include(FaceanimDependencies)
include(FaceanimTesting)

add_subdirectory(lib/core)
add_subdirectory(lib/text)
add_subdirectory(lib/anim)
add_subdirectory(lib/audio)
add_subdirectory(lib/face)
add_subdirectory(lib/deform)
add_subdirectory(lib/render)
add_subdirectory(lib/output)
add_subdirectory(lib/cli)
add_subdirectory(app)
add_subdirectory(tools)
add_subdirectory(tests)
if(FACEANIM_BENCHMARKS)
  add_subdirectory(bench)
endif()
