add_library(faceanim_anim STATIC
  placeholder.cpp)
target_include_directories(faceanim_anim PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_anim PUBLIC faceanim_text tomlplusplus::tomlplusplus)

# Letter database and the speech frame rule (helper "speech").
target_sources(faceanim_anim PRIVATE letters.cpp speech.cpp)
target_link_libraries(faceanim_anim PUBLIC fmt::fmt)
faceanim_add_test(faceanim_letters_test letters_test.cpp speech_test.cpp)
target_link_libraries(faceanim_letters_test PRIVATE faceanim_anim)
