add_library(faceanim_deform STATIC
  deform.cpp
  fibres.cpp
  muscle.cpp
  normals.cpp)
target_include_directories(faceanim_deform PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_deform PUBLIC faceanim_face)

faceanim_add_test(faceanim_deform_test normals_test.cpp muscle_test.cpp deform_test.cpp)
target_link_libraries(faceanim_deform_test PRIVATE faceanim_deform)

# The deformation on the bundled face and on Waters' face, with the letter and
# expression databases (skips what is absent).
faceanim_add_test(faceanim_deform_face_test face_deform_test.cpp)
target_link_libraries(faceanim_deform_face_test PRIVATE faceanim_deform faceanim_anim)

# The head's turn about the neck: on a synthetic face and the bundled one.
faceanim_add_test(faceanim_head_test head_test.cpp)

# The fibres follow the skin under every muscle and never pass through it.
faceanim_add_test(faceanim_fibres_test fibres_test.cpp)
target_link_libraries(faceanim_fibres_test PRIVATE faceanim_deform)
target_link_libraries(faceanim_head_test PRIVATE faceanim_deform)
