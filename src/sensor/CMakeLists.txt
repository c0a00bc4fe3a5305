add_library(aeoss_sensor STATIC sensor.cpp kernel.cpp noise.cpp auto_gain.cpp)
target_link_libraries(aeoss_sensor PUBLIC aeoss_core)
# sqrt without errno, so the per-element loops vectorize (no value changes).
target_compile_options(aeoss_sensor PRIVATE -fno-math-errno)
