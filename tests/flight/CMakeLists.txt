aeoss_test(flight_test SOURCES flight_path_test.cpp LIBS aeoss_flight aeoss_scene ${GeographicLib_LIBRARIES})
target_include_directories(flight_test SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
