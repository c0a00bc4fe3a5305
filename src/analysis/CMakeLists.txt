add_library(aeoss_analysis STATIC truth.cpp mtf.cpp acquire.cpp image_difference.cpp)
target_link_libraries(aeoss_analysis PUBLIC aeoss_scan aeoss_sensor nlohmann_json::nlohmann_json
                                     PRIVATE fmt::fmt)
# OpenImageIO's convolve as a peer of Frame 4 in the study only: linked by the study, not
# by the executable (which loads OpenImageIO only on use, output/image_codec.hpp).
add_library(aeoss_oiio_peer STATIC oiio_convolve.cpp)
target_link_libraries(aeoss_oiio_peer PUBLIC aeoss_sensor PRIVATE OpenImageIO::OpenImageIO)
