add_executable(faceanim
  main.cpp
  cmd_check.cpp
  cmd_info.cpp
  cmd_plan.cpp
  cmd_pose.cpp
  cmd_say.cpp
  cmd_sheet.cpp
  label_font.cpp)
target_include_directories(faceanim PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(faceanim PRIVATE FACEANIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(faceanim PRIVATE
  faceanim_options faceanim_core faceanim_text faceanim_anim faceanim_audio faceanim_face faceanim_deform
  faceanim_render faceanim_output faceanim_cli CLI11::CLI11)
find_package(Freetype REQUIRED)  # sheet labels: OIIO 2.4.7's render_text garbles non-ASCII
target_link_libraries(faceanim PRIVATE Freetype::Freetype)
