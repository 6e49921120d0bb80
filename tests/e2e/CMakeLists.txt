# End-to-end tests of `faceanim say` and `sheet` (they run the binary) and measured checks
# of the letter shapes on the deformed default face.

# faceanim_add_e2e_test(NAME SOURCE [LIBRARIES...]): a test program that runs the faceanim
# binary (built first; its path in FACEANIM_BIN, the source tree in FACEANIM_SOURCE_ROOT,
# what run.h reads), labelled e2e.
function(faceanim_add_e2e_test name source)
  faceanim_add_test(${name} ${source} LABELS e2e)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FACEANIM_BIN="$<TARGET_FILE:faceanim>" FACEANIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} faceanim)
endfunction()

faceanim_add_test(faceanim_shapes_test shapes_test.cpp)
target_link_libraries(faceanim_shapes_test PRIVATE faceanim_anim faceanim_face faceanim_deform)
target_include_directories(faceanim_shapes_test PRIVATE ${PROJECT_SOURCE_DIR})  # app/speech_common.h: the inputs as say loads them
target_link_libraries(faceanim_shapes_test PRIVATE faceanim_render faceanim_text)
# The tongue on the deformed default face: reaches its targets, never through the teeth.
faceanim_add_test(faceanim_tongue_test tongue_test.cpp)
target_link_libraries(faceanim_tongue_test PRIVATE faceanim_anim faceanim_face faceanim_deform)
target_include_directories(faceanim_tongue_test PRIVATE ${PROJECT_SOURCE_DIR})  # app/speech_common.h: the inputs as say loads them
target_link_libraries(faceanim_tongue_test PRIVATE faceanim_render faceanim_text)

faceanim_add_e2e_test(faceanim_say_test say_test.cpp nlohmann_json::nlohmann_json)

faceanim_add_test(faceanim_say_golden_test say_golden_test.cpp LABELS golden)
target_link_libraries(faceanim_say_golden_test PRIVATE faceanim_golden_compare)
target_compile_definitions(faceanim_say_golden_test PRIVATE
  FACEANIM_BIN="$<TARGET_FILE:faceanim>" FACEANIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
  FACEANIM_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(faceanim_say_golden_test faceanim)

# `faceanim check` and `plan` end to end (helper "text"): exit codes, messages, the
# paper's example as JSON.
faceanim_add_e2e_test(faceanim_cli_test cli_test.cpp nlohmann_json::nlohmann_json)

# Every bundled expression measured on the deformed default face (FACS magnitudes), and
# the eyelids: no flips, no lid inside an eye, shut lids close.
faceanim_add_test(faceanim_expressions_face_test expressions_face_test.cpp)
target_link_libraries(faceanim_expressions_face_test PRIVATE faceanim_anim faceanim_face faceanim_deform)
target_include_directories(faceanim_expressions_face_test PRIVATE ${PROJECT_SOURCE_DIR})  # app/speech_common.h: the inputs as say loads them
target_link_libraries(faceanim_expressions_face_test PRIVATE faceanim_render faceanim_text)

# Lip sync with the voice measured against an independent espeak-ng run (docs/audio.md,
# "Measured sync"): keyframes within 20 ms of their phonemes, speech.wav as long as the frames.
faceanim_add_e2e_test(faceanim_audio_sync_test audio_sync_test.cpp faceanim_core nlohmann_json::nlohmann_json
  PkgConfig::ESPEAK_NG PkgConfig::SNDFILE)

# `say --export-obj`: the OBJ sequence loads, equals `pose` for the same state, and
# states.json names every muscle.
faceanim_add_e2e_test(faceanim_mesh_sequence_test mesh_sequence_test.cpp faceanim_face nlohmann_json::nlohmann_json)

# `plan --cues` and `say --cues`: Rhubarb Lip Sync's TSV and JSON mouth cues.
faceanim_add_e2e_test(faceanim_cues_e2e_test cues_test.cpp nlohmann_json::nlohmann_json)

# --alpha end to end (say, pose): coverage alpha, straight PNG against premultiplied EXR,
# opaque RGB without it.
faceanim_add_e2e_test(faceanim_alpha_test alpha_test.cpp OpenImageIO::OpenImageIO)

# Ctrl-C during a heavy frame: stops between tiles, a second signal at once, nothing left
# under a final name.
faceanim_add_e2e_test(faceanim_interrupt_e2e_test interrupt_test.cpp)

# The data files given on the command line and the input text from a pipe: size limits,
# devices and FIFOs refused, a bad rig's own error first, one "error:" per message.
faceanim_add_e2e_test(faceanim_data_files_test data_files_test.cpp nlohmann_json::nlohmann_json)

# say's output folder (issue 13): a full disk (on a tmpfs where mounting is allowed),
# shards started together, planted symlinks, a folder in the way, an empty --frames.
faceanim_add_e2e_test(faceanim_output_dir_test output_dir_test.cpp faceanim_output)

# `plan --voice-file` and `say --voice-file`: a recording times the mouth; speech.wav keeps
# its rate and channels; unreadable files and other texts are reported.
faceanim_add_e2e_test(faceanim_voice_file_e2e_test voice_file_test.cpp nlohmann_json::nlohmann_json PkgConfig::SNDFILE)
