add_library(faceanim_output STATIC
  frame_writer.cpp
  image_writer.cpp)
target_include_directories(faceanim_output PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_output
  PUBLIC faceanim_anim faceanim_deform faceanim_core OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_link_libraries(faceanim_output PRIVATE faceanim_options)
faceanim_add_test(faceanim_output_test image_writer_test.cpp frame_writer_test.cpp)
target_link_libraries(faceanim_output_test PRIVATE faceanim_output)

# The timing sidecar and the output-folder rules of `say`.
target_sources(faceanim_output PRIVATE sidecar.cpp frame_dir.cpp)
target_link_libraries(faceanim_output PUBLIC fmt::fmt)
faceanim_add_test(faceanim_frame_dir_test frame_dir_test.cpp)
target_link_libraries(faceanim_frame_dir_test PRIVATE faceanim_output)
faceanim_add_test(faceanim_sidecar_test sidecar_test.cpp)
target_link_libraries(faceanim_sidecar_test PRIVATE faceanim_output faceanim_counting_allocator)

# OBJ export of a deformed face, for `faceanim pose --export-obj` (helper "deform").
target_sources(faceanim_output PRIVATE obj.cpp)
faceanim_add_test(faceanim_obj_test obj_test.cpp)
target_link_libraries(faceanim_obj_test PRIVATE faceanim_output)

# speech.wav of `say --audio` (libsndfile).
target_sources(faceanim_output PRIVATE audio_writer.cpp)
target_link_libraries(faceanim_output PRIVATE PkgConfig::SNDFILE)
faceanim_add_test(faceanim_audio_writer_test audio_writer_test.cpp)
target_link_libraries(faceanim_audio_writer_test PRIVATE faceanim_output PkgConfig::SNDFILE)

# The mesh sequence and face states of `say --export-obj`.
target_sources(faceanim_output PRIVATE mesh_sequence.cpp)

# Mouth cues in Rhubarb Lip Sync's TSV and JSON, for `say` and `plan --cues`.
target_sources(faceanim_output PRIVATE cues.cpp)
faceanim_add_test(faceanim_cues_test cues_test.cpp)
target_link_libraries(faceanim_cues_test PRIVATE faceanim_output faceanim_text)
