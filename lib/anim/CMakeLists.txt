# The animation stage: the expression database, the timing model, the timeline of
# keyframes and its sampling at a fixed frame rate; the letter database and the speech
# track are added below.
add_library(faceanim_anim STATIC
  expressions.cpp
  interpolation.cpp
  timeline.cpp
  timing.cpp)
target_include_directories(faceanim_anim PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_anim PUBLIC faceanim_text tomlplusplus::tomlplusplus)

faceanim_add_test(faceanim_anim_test
  expressions_test.cpp
  interpolation_test.cpp
  timeline_test.cpp)
target_link_libraries(faceanim_anim_test PRIVATE faceanim_anim)

# Letter database, the speech frame rule and the speech track (helper "speech").
target_sources(faceanim_anim PRIVATE letters.cpp speech.cpp speech_track.cpp)
target_link_libraries(faceanim_anim PUBLIC fmt::fmt)
faceanim_add_test(faceanim_letters_test letters_test.cpp speech_test.cpp)
target_link_libraries(faceanim_letters_test PRIVATE faceanim_anim)

# The idle and conversational motion of a speaking face: blinks, gaze, head (anim/life.h).
target_sources(faceanim_anim PRIVATE life.cpp)
target_link_libraries(faceanim_anim PUBLIC glm::glm)
faceanim_add_test(faceanim_life_test life_test.cpp)
target_link_libraries(faceanim_life_test PRIVATE faceanim_anim)

# SpeechFrames: frames on demand, memory bounded by the text (a counted heap).
faceanim_add_test(faceanim_speech_frames_test speech_frames_test.cpp)
target_link_libraries(faceanim_speech_frames_test PRIVATE faceanim_anim faceanim_counting_allocator)
