add_library(aeoss_flight STATIC flight_path.cpp geodesic_path.cpp attitude.cpp solar_position.cpp track.cpp
                         sensor_reader.cpp)
target_link_libraries(aeoss_flight PUBLIC aeoss_core PRIVATE aeoss_sensor fmt::fmt ${GeographicLib_LIBRARIES})
target_include_directories(aeoss_flight SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
