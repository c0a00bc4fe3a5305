add_library(aeoss_core STATIC error.cpp environment.cpp memory.cpp toml_reader.cpp)
target_include_directories(aeoss_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(aeoss_core PUBLIC aeoss_options glm::glm PRIVATE tomlplusplus::tomlplusplus TBB::tbb)
