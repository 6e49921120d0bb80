add_library(faceanim_anim STATIC
  placeholder.cpp)
target_include_directories(faceanim_anim PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_anim PUBLIC faceanim_text tomlplusplus::tomlplusplus)
