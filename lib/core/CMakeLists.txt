add_library(faceanim_core STATIC
  diagnostics.cpp
  file_io.cpp
  paths.cpp
  suggest.cpp
  toml_reader.cpp
  utf8.cpp)
target_include_directories(faceanim_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_core PUBLIC faceanim_options fmt::fmt glm::glm tomlplusplus::tomlplusplus)
target_compile_definitions(faceanim_core PRIVATE
  FACEANIM_SOURCE_DATA_DIR="${FACEANIM_SOURCE_DATA_DIR}"
  FACEANIM_SOURCE_SCENES_DIR="${FACEANIM_SOURCE_SCENES_DIR}"
  FACEANIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")

if(NOT FACEANIM_FUZZ)
  faceanim_add_test(faceanim_core_test diagnostics_test.cpp file_io_test.cpp suggest_test.cpp toml_reader_test.cpp utf8_test.cpp)
  target_link_libraries(faceanim_core_test PRIVATE faceanim_core)
endif()
