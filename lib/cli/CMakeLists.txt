# What the command line needs around a long run and nothing else does: the progress bar
# on stderr and turning SIGINT/SIGTERM into a flag.
add_library(faceanim_cli STATIC
  interrupt.cpp
  progress.cpp)
target_include_directories(faceanim_cli PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_cli PRIVATE faceanim_options fmt::fmt)

faceanim_add_test(faceanim_progress_test progress_test.cpp)
target_link_libraries(faceanim_progress_test PRIVATE faceanim_cli)

faceanim_add_test(faceanim_interrupt_test interrupt_test.cpp)
target_link_libraries(faceanim_interrupt_test PRIVATE faceanim_cli)
