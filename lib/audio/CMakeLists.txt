# lib/audio: the voice (espeak-ng) and the letter timing it gives (docs/audio.md).
add_library(faceanim_audio STATIC speech_audio.cpp)
target_include_directories(faceanim_audio PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_audio PUBLIC faceanim_anim PRIVATE PkgConfig::ESPEAK_NG)
faceanim_add_test(faceanim_audio_test speech_audio_test.cpp)
target_link_libraries(faceanim_audio_test PRIVATE faceanim_audio)
