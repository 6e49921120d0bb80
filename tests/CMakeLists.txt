# End-to-end and golden tests live here; unit tests sit beside their modules in lib/.
add_subdirectory(golden)
add_subdirectory(e2e)
