# lib/audio: the voice (espeak-ng) and the letter timing it gives (docs/audio.md).
add_library(faceanim_audio STATIC speech_audio.cpp)
target_include_directories(faceanim_audio PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_audio PUBLIC faceanim_anim PRIVATE PkgConfig::ESPEAK_NG)
faceanim_add_test(faceanim_audio_test speech_audio_test.cpp)
target_link_libraries(faceanim_audio_test PRIVATE faceanim_audio)

# A recorded voice (say --voice-file): MFCC features, multi-resolution DTW, and the
# recording read with libsndfile and aligned with espeak-ng's rendition.
target_sources(faceanim_audio PRIVATE features.cpp dtw.cpp voice_file.cpp)
target_link_libraries(faceanim_audio PRIVATE PkgConfig::SNDFILE fmt::fmt)
faceanim_add_test(faceanim_voice_align_test features_test.cpp dtw_test.cpp)
target_link_libraries(faceanim_voice_align_test PRIVATE faceanim_audio)
# The alignment measured on espeak-ng renditions with other voices, rates and pitches as
# "recordings" whose letter times are known (docs/audio.md, "Measured alignment").
faceanim_add_test(faceanim_voice_file_test voice_file_test.cpp)
target_link_libraries(faceanim_voice_file_test PRIVATE faceanim_audio faceanim_text PkgConfig::SNDFILE)
