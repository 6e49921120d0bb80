# Golden images of the renderer (CTest label "golden"); references in this folder,
# regenerated only by scripts/update-goldens.
add_library(faceanim_golden_scenes STATIC golden_scenes.cpp)
target_include_directories(faceanim_golden_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(faceanim_golden_scenes PUBLIC faceanim_render faceanim_output
  PRIVATE faceanim_test_face faceanim_options faceanim_deform faceanim_anim)

# The comparison with a reference, shared with tests/e2e's say goldens.
add_library(faceanim_golden_compare STATIC golden_compare.cpp)
target_include_directories(faceanim_golden_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(faceanim_golden_compare PUBLIC GTest::gtest OpenImageIO::OpenImageIO
  PRIVATE faceanim_options)
faceanim_add_test(faceanim_golden_compare_test golden_compare_test.cpp)
target_link_libraries(faceanim_golden_compare_test PRIVATE faceanim_golden_compare)

faceanim_add_test(faceanim_golden_test golden_test.cpp LABELS golden)
target_link_libraries(faceanim_golden_test PRIVATE faceanim_golden_scenes faceanim_golden_compare)
target_compile_definitions(faceanim_golden_test PRIVATE
  FACEANIM_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")

add_executable(faceanim_golden_update golden_update.cpp)
target_link_libraries(faceanim_golden_update PRIVATE faceanim_golden_scenes faceanim_options)

# Development tool: render the test face with a scene file.
add_executable(faceanim_render_preview render_preview.cpp)
target_link_libraries(faceanim_render_preview PRIVATE faceanim_render faceanim_output faceanim_test_face
  faceanim_options)
