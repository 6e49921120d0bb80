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
