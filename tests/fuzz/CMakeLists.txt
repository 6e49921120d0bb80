# libFuzzer targets (FACEANIM_FUZZ=ON, clang)
