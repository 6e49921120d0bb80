# Programs that make the project's data (committed output lives in data/).
add_subdirectory(facegen)
