add_library(aeoss_analysis STATIC truth.cpp mtf.cpp acquire.cpp image_difference.cpp oiio_convolve.cpp)
target_link_libraries(aeoss_analysis PUBLIC aeoss_scan aeoss_sensor nlohmann_json::nlohmann_json
                                     PRIVATE fmt::fmt OpenImageIO::OpenImageIO)
