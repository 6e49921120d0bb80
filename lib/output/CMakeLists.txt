add_library(faceanim_output STATIC
  placeholder.cpp)
target_include_directories(faceanim_output PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(faceanim_output PUBLIC faceanim_render OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
