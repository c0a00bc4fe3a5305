add_library(aeoss_sensor STATIC sensor.cpp)
target_link_libraries(aeoss_sensor PUBLIC aeoss_core)
