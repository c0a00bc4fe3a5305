aeoss_test(sensor_test SOURCES sensor_test.cpp LIBS aeoss_sensor)
