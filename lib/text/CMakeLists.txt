# The text front end: UTF-8 decoding, Turkish letters, the tag parser → text::Script.
# Needs only faceanim_core (and fmt), so the fuzz build can compile it with clang alone.
add_library(faceanim_text STATIC
  decode.cpp
  parser.cpp
  script.cpp
  source.cpp
  turkish.cpp)
target_include_directories(faceanim_text PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_text PUBLIC faceanim_core)

if(NOT FACEANIM_FUZZ)
  faceanim_add_test(faceanim_text_test
    decode_test.cpp
    parser_test.cpp
    script_test.cpp
    turkish_test.cpp)
  target_link_libraries(faceanim_text_test PRIVATE faceanim_text)
endif()
