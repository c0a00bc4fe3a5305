add_library(aeoss_output STATIC output.cpp atomic_file.cpp spool.cpp png.cpp tape.cpp rgb_image.cpp)
target_link_libraries(aeoss_output PUBLIC aeoss_sensor nlohmann_json::nlohmann_json
                                   PRIVATE OpenImageIO::OpenImageIO fmt::fmt PkgConfig::SPNG)
target_sources(aeoss_output PRIVATE truth_image.cpp)
target_link_libraries(aeoss_output PRIVATE OpenEXR::OpenEXR)
