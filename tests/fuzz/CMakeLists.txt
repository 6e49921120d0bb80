# libFuzzer targets (FACEANIM_FUZZ=ON, clang). The top-level CMakeLists builds only the
# libraries they need and this folder in that mode. scripts/fuzz runs them; each target
# has its seed corpus in corpus/<name>/ (docs/fuzzing.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz build needs clang++ (cmake --preset fuzz)")
endif()

# Instrument the libraries too, so the fuzzer sees their coverage and the sanitizers
# check their code.
target_compile_options(faceanim_options INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(faceanim_options INTERFACE -fsanitize=address,undefined)

# The scene reader without the rest of lib/render (Embree, TBB, the tracer): scene.cpp
# needs only lib/core and lib/face's material names.
add_library(faceanim_fuzz_scene STATIC ${PROJECT_SOURCE_DIR}/lib/render/scene.cpp)
target_include_directories(faceanim_fuzz_scene PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_fuzz_scene
  PUBLIC faceanim_face faceanim_core glm::glm
  PRIVATE faceanim_options tomlplusplus::tomlplusplus fmt::fmt)

# The letter and expression readers without the timeline and the speech track.
add_library(faceanim_fuzz_anim STATIC
  ${PROJECT_SOURCE_DIR}/lib/anim/expressions.cpp
  ${PROJECT_SOURCE_DIR}/lib/anim/letters.cpp
  ${PROJECT_SOURCE_DIR}/lib/anim/timing.cpp)
target_include_directories(faceanim_fuzz_anim PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_fuzz_anim
  PUBLIC faceanim_text faceanim_core glm::glm
  PRIVATE faceanim_options tomlplusplus::tomlplusplus fmt::fmt)

# faceanim_add_fuzz(NAME SOURCE LIBRARIES...): target faceanim_NAME_fuzz.
function(faceanim_add_fuzz name source)
  add_executable(faceanim_${name}_fuzz ${source})
  target_include_directories(faceanim_${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(faceanim_${name}_fuzz PRIVATE faceanim_options ${ARGN})
  target_compile_options(faceanim_${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(faceanim_${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()

faceanim_add_fuzz(parse parse_fuzz.cpp faceanim_text)
faceanim_add_fuzz(scene scene_fuzz.cpp faceanim_fuzz_scene)
faceanim_add_fuzz(letters letters_fuzz.cpp faceanim_fuzz_anim)
faceanim_add_fuzz(expressions expressions_fuzz.cpp faceanim_fuzz_anim)
faceanim_add_fuzz(face face_fuzz.cpp faceanim_face)
faceanim_add_fuzz(obj obj_fuzz.cpp faceanim_face)

# lib/core's excerpts, message formatting and "did you mean" search run once per
# diagnostic over up to 200 characters; recording every comparison there for libFuzzer
# (trace-cmp) cost a fifth of the parser target's time and tells the fuzzer nothing about
# the readers' branches. Edge coverage and the sanitizers stay on (docs/fuzzing.md).
set_source_files_properties(
  ${PROJECT_SOURCE_DIR}/lib/core/diagnostics.cpp ${PROJECT_SOURCE_DIR}/lib/core/suggest.cpp
  ${PROJECT_SOURCE_DIR}/lib/core/utf8.cpp
  DIRECTORY ${PROJECT_SOURCE_DIR}/lib/core
  PROPERTIES COMPILE_OPTIONS "-fno-sanitize-coverage=trace-cmp")
