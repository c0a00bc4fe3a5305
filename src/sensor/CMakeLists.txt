add_library(aeoss_sensor STATIC sensor.cpp kernel.cpp noise.cpp auto_gain.cpp)
target_link_libraries(aeoss_sensor PUBLIC aeoss_core)
