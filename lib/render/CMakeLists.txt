add_library(faceanim_render STATIC
  placeholder.cpp)
target_include_directories(faceanim_render PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_render PUBLIC faceanim_deform faceanim_face embree TBB::tbb)
