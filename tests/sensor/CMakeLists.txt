aeoss_test(sensor_test SOURCES sensor_test.cpp auto_gain_test.cpp sensor_reader_test.cpp LIBS aeoss_sensor aeoss_flight)
