# Compile options shared by every target of the project.
add_library(faceanim_options INTERFACE)
target_compile_options(faceanim_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(FACEANIM_WERROR)
  target_compile_options(faceanim_options INTERFACE -Werror)
endif()
if(FACEANIM_SANITIZE)
  target_compile_options(faceanim_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(faceanim_options INTERFACE -fsanitize=address,undefined)
endif()
