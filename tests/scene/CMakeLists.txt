aeoss_test(scene_test SOURCES scene_test.cpp models_test.cpp polyhedron_test.cpp terrain_test.cpp priority_test.cpp LIBS aeoss_scene)

# `aeoss compile` on the shipped scenes and on bad inputs (exit code 3, file:line:column).
add_test(NAME scene.compile_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compile_cli_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})

# Readers of real data: DEMs (GDAL), footprints (OGR), meshes (Assimp).
aeoss_test(geodata_test SOURCES geodata_test.cpp footprints_test.cpp LIBS aeoss_scene GDAL::GDAL
           ${GeographicLib_LIBRARIES})
target_include_directories(geodata_test SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
