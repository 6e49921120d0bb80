add_library(faceanim_text STATIC
  placeholder.cpp)
target_include_directories(faceanim_text PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_text PUBLIC faceanim_core)
