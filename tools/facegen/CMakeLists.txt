# The generator of the default face: `faceanim_facegen` rewrites data/face/ (see the
# README, section "face"). Its output is committed; rerun it after changing the sculpt.
add_executable(faceanim_facegen
  main.cpp
  mesher.cpp
  parts.cpp
  preview.cpp
  rig.cpp
  sculpt.cpp)
target_include_directories(faceanim_facegen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(faceanim_facegen PRIVATE
  faceanim_options faceanim_face faceanim_core CLI11::CLI11 OpenImageIO::OpenImageIO fmt::fmt glm::glm)
