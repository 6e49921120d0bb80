add_library(faceanim_face STATIC
  face.cpp
  face_io.cpp
  fibres.cpp
  obj.cpp
  skin_zones.cpp
  waters.cpp)
target_include_directories(faceanim_face PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_face PUBLIC faceanim_core PRIVATE tomlplusplus::tomlplusplus fmt::fmt)

faceanim_add_test(faceanim_face_test face_test.cpp face_io_test.cpp obj_test.cpp default_face_test.cpp skin_zones_test.cpp
  fibres_test.cpp)
target_link_libraries(faceanim_face_test PRIVATE faceanim_face)

faceanim_add_test(faceanim_waters_test waters_test.cpp)
target_link_libraries(faceanim_waters_test PRIVATE faceanim_face)
