add_library(faceanim_deform STATIC
  placeholder.cpp)
target_include_directories(faceanim_deform PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_deform PUBLIC faceanim_face)
