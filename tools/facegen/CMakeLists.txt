# The generator of the default face: `faceanim_facegen` rewrites data/face/ (see the
# docs/face.md, "The default head"). Its output is committed; rerun it after changing the sculpt
# (faceanim_facegen_test fails while the committed data differs from what it makes).
add_library(faceanim_facegen_lib STATIC
  ear.cpp
  eyes.cpp
  fibres.cpp
  grid.cpp
  half_mesh.cpp
  holes.cpp
  jaw_weights.cpp
  lids.cpp
  mesher.cpp
  mouth.cpp
  neck.cpp
  nostril.cpp
  parts.cpp
  preview.cpp
  rig.cpp
  sculpt.cpp
  tongue.cpp)
target_include_directories(faceanim_facegen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(faceanim_facegen_lib PUBLIC faceanim_options faceanim_face faceanim_deform faceanim_core
  faceanim_render
  PRIVATE OpenImageIO::OpenImageIO fmt::fmt glm::glm)

add_executable(faceanim_facegen main.cpp)
target_link_libraries(faceanim_facegen PRIVATE faceanim_facegen_lib CLI11::CLI11 fmt::fmt)

faceanim_add_test(faceanim_facegen_test facegen_test.cpp)
target_link_libraries(faceanim_facegen_test PRIVATE faceanim_facegen_lib)
