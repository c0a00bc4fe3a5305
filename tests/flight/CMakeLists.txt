aeoss_test(flight_test
  SOURCES flight_path_test.cpp geodesic_path_test.cpp attitude_test.cpp solar_position_test.cpp
          track_test.cpp house_timelapse_test.cpp
  LIBS aeoss_flight aeoss_scene aeoss_view aeoss_illuminate ${GeographicLib_LIBRARIES})
target_include_directories(flight_test SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})

# `aeoss path` against the manifests `aeoss render` writes.
aeoss_test(path_verb_test SOURCES path_verb_test.cpp LIBS aeoss_app)

add_test(NAME cli.path
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/path_cli_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})
