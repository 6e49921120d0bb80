# End-to-end and golden tests live here, and the fixtures tests share; unit tests sit
# beside their modules in lib/.
add_subdirectory(fixtures)
add_subdirectory(golden)
add_subdirectory(e2e)
