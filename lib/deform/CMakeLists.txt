add_library(faceanim_deform STATIC
  deform.cpp
  muscle.cpp
  normals.cpp)
target_include_directories(faceanim_deform PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_deform PUBLIC faceanim_face)

faceanim_add_test(faceanim_deform_test normals_test.cpp muscle_test.cpp deform_test.cpp)
target_link_libraries(faceanim_deform_test PRIVATE faceanim_deform)
