# Google Benchmark programs (built when FACEANIM_BENCHMARKS is ON). Figures in the README.
add_executable(faceanim_render_bench render_bench.cpp)
target_link_libraries(faceanim_render_bench PRIVATE
  faceanim_render faceanim_output faceanim_options embree benchmark::benchmark)
