# Google Benchmark programs (built when FACEANIM_BENCHMARKS is ON). Figures in docs/performance.md.
add_executable(faceanim_render_bench render_bench.cpp)
target_link_libraries(faceanim_render_bench PRIVATE
  faceanim_render faceanim_output faceanim_test_face faceanim_options embree benchmark::benchmark)

# The deformation per frame (helper "deform").
add_executable(faceanim_deform_bench deform_bench.cpp)
target_link_libraries(faceanim_deform_bench PRIVATE faceanim_deform faceanim_options benchmark::benchmark)

# Parsing an input text, 1 to 64 KiB (helper "text"): time per KiB, to show it is linear.
add_executable(faceanim_text_bench text_bench.cpp)
target_link_libraries(faceanim_text_bench PRIVATE faceanim_text faceanim_options benchmark::benchmark)

# The bare Embree loop that `say` is measured against (scripts/bench-ratio): the same
# text, frames, geometry, camera rays and PNGs, one shadow ray per sample, no shading.
add_executable(faceanim_bare_loop bare_loop.cpp)
target_include_directories(faceanim_bare_loop PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(faceanim_bare_loop PRIVATE CLI11::CLI11
  faceanim_options faceanim_core faceanim_text faceanim_anim faceanim_face faceanim_deform
  faceanim_render faceanim_output embree TBB::tbb)

# One frame against a 64-spp reference: PSNR over the face region and CPU time.
add_executable(faceanim_face_psnr face_psnr.cpp)
target_include_directories(faceanim_face_psnr PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(faceanim_face_psnr PRIVATE CLI11::CLI11
  faceanim_options faceanim_core faceanim_text faceanim_anim faceanim_face faceanim_deform
  faceanim_render faceanim_output)
