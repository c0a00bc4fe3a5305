add_library(aeoss_output STATIC output.cpp atomic_file.cpp spool.cpp png.cpp tape.cpp rgb_image.cpp
                                zlib_stream.cpp
                                image_codec.cpp)
target_link_libraries(aeoss_output PUBLIC aeoss_sensor nlohmann_json::nlohmann_json
                                   PRIVATE fmt::fmt PkgConfig::SPNG ${CMAKE_DL_LIBS})
target_sources(aeoss_output PRIVATE truth_image.cpp)
target_link_libraries(aeoss_output PRIVATE OpenEXR::OpenEXR)

# OpenImageIO, with the ~260 shared libraries Debian's build of it needs, in a module of
# its own that output/image_codec.cpp opens on first use (output/image_codec.hpp): a run
# that never reads or writes an image through it does not load them.
add_library(aeoss_image_codec MODULE image_codec_oiio.cpp)
target_include_directories(aeoss_image_codec PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(aeoss_image_codec PRIVATE aeoss_options OpenImageIO::OpenImageIO)
set_target_properties(aeoss_image_codec PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                   VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(aeoss_output PRIVATE
  AEOSS_IMAGE_CODEC_MODULE="$<TARGET_FILE:aeoss_image_codec>")
add_dependencies(aeoss_output aeoss_image_codec)
