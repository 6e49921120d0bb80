include(GoogleTest)

# faceanim_add_test(NAME sources... [LABELS label...])
# A GoogleTest program whose tests CTest discovers one by one.
function(faceanim_add_test name)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE faceanim_options GTest::gtest GTest::gmock GTest::gtest_main)
  set(labels unit ${ARG_LABELS})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()
