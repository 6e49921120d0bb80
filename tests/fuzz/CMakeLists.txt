# libFuzzer targets (FACEANIM_FUZZ=ON, clang). The top-level CMakeLists builds only
# lib/core, lib/text and this folder in that mode. scripts/fuzz runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz build needs clang++ (cmake --preset fuzz)")
endif()

# Instrument the libraries too, so the fuzzer sees their coverage and the sanitizers
# check their code.
target_compile_options(faceanim_options INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(faceanim_options INTERFACE -fsanitize=address,undefined)

add_executable(faceanim_parse_fuzz parse_fuzz.cpp)
target_link_libraries(faceanim_parse_fuzz PRIVATE faceanim_options faceanim_text)
target_compile_options(faceanim_parse_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(faceanim_parse_fuzz PRIVATE -fsanitize=fuzzer)
