add_library(faceanim_face STATIC
  face.cpp
  face_io.cpp
  obj.cpp)
target_include_directories(faceanim_face PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_face PUBLIC faceanim_core PRIVATE tomlplusplus::tomlplusplus)
# Waters' classic-format importer (waters.cpp) is written by the deform work; until it
# lands, a stub that refuses Waters folders keeps the tree linking.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/waters.cpp)
  target_sources(faceanim_face PRIVATE waters.cpp)
else()
  target_sources(faceanim_face PRIVATE waters_stub.cpp)
endif()

faceanim_add_test(faceanim_face_test face_test.cpp face_io_test.cpp)
target_link_libraries(faceanim_face_test PRIVATE faceanim_face)
