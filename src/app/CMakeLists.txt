add_library(aeoss_app STATIC pipeline.cpp frame_terrain.cpp batch.cpp interrupt.cpp render.cpp compile.cpp path.cpp crosscheck.cpp
            sensor_verb.cpp video.cpp compare_verb.cpp truth_verb.cpp acquire_verb.cpp)
target_link_libraries(aeoss_app
  PUBLIC aeoss_scene aeoss_flight aeoss_illuminate aeoss_view aeoss_scan aeoss_sensor
         aeoss_raycast aeoss_output aeoss_analysis
  PRIVATE CLI11::CLI11 fmt::fmt TBB::tbb nlohmann_json::nlohmann_json)

add_executable(aeoss main.cpp)
target_link_libraries(aeoss PRIVATE aeoss_app CLI11::CLI11 fmt::fmt)
