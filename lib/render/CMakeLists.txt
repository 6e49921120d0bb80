add_library(faceanim_render STATIC
  adaptive.cpp
  brdf.cpp
  camera.cpp
  device.cpp
  geometry.cpp
  hair.cpp
  integrator.cpp
  lights.cpp
  occlusion.cpp
  renderer.cpp
  sampling.cpp
  scene.cpp
  subdivision.cpp
  tiles.cpp
  vertex_attributes.cpp)
target_include_directories(faceanim_render PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_render
  PUBLIC faceanim_deform faceanim_face faceanim_core embree TBB::tbb glm::glm
  PRIVATE faceanim_options tomlplusplus::tomlplusplus fmt::fmt)

faceanim_add_test(faceanim_render_test
  adaptive_test.cpp
  camera_test.cpp
  renderer_test.cpp
  scene_test.cpp
  sampling_test.cpp
  subdivision_test.cpp

  hair_test.cpp
  fibres_render_test.cpp
  occlusion_test.cpp)
target_link_libraries(faceanim_render_test PRIVATE faceanim_render faceanim_test_face faceanim_render_checks)

# The tracing loop: -O3 and no errno from sqrt (its result is IEEE-exact either way), so
# sqrtss needs no branch to libm. Neither changes a bit of the output (no fast-math, no
# FMA contraction on x86-64's SSE2 baseline); checked against a build without them.
set_source_files_properties(adaptive.cpp brdf.cpp geometry.cpp hair.cpp integrator.cpp lights.cpp occlusion.cpp
  renderer.cpp sampling.cpp tiles.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>;-fno-math-errno")

# The wrinkle map: fine wrinkles shaded as grooves (face::Wrinkle).
target_sources(faceanim_render PRIVATE wrinkles.cpp)

# The bundled scenes' framing of the default face.
faceanim_add_test(faceanim_framing_test framing_test.cpp)
target_link_libraries(faceanim_framing_test PRIVATE faceanim_render faceanim_face faceanim_core glm::glm)

# The eyes: an analytic cornea that refracts and reflects, a procedural iris (eye.h).
target_sources(faceanim_render PRIVATE eye.cpp)
set_source_files_properties(eye.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>;-fno-math-errno")
faceanim_add_test(faceanim_eye_test eye_test.cpp)
target_link_libraries(faceanim_eye_test PRIVATE faceanim_render faceanim_face faceanim_core faceanim_render_checks glm::glm)

# The skin: pre-integrated scattering, pores, blotches, beard, lips (skin.h).
target_sources(faceanim_render PRIVATE skin.cpp)
set_source_files_properties(skin.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>;-fno-math-errno")
faceanim_add_test(faceanim_skin_test skin_test.cpp)
target_link_libraries(faceanim_skin_test PRIVATE faceanim_render faceanim_face faceanim_test_face faceanim_core faceanim_render_checks glm::glm)
