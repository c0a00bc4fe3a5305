aeoss_test(scene_test SOURCES scene_test.cpp models_test.cpp polyhedron_test.cpp terrain_test.cpp priority_test.cpp
           roof_test.cpp skeleton_test.cpp LIBS aeoss_scene)

# `aeoss compile` on the shipped scenes and on bad inputs (exit code 3, file:line:column).
add_test(NAME scene.compile_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compile_cli_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})

# The valley-town DTED and SRTM tiles (2.9 MB each) are made in the build folder by the
# generator that made the other valley-town files, with GDAL's tools, not kept in git.
set(valley_tiles ${CMAKE_CURRENT_BINARY_DIR}/valley-tiles)
add_test(NAME scene.valley_tiles
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/terrain/valley-town/generate.py --tiles ${valley_tiles})
set_tests_properties(scene.valley_tiles PROPERTIES FIXTURES_SETUP valley_tiles)

# Readers of real data: DEMs (GDAL), footprints (OGR), meshes (Assimp).
aeoss_test(geodata_test SOURCES geodata_test.cpp footprints_test.cpp LIBS aeoss_scene GDAL::GDAL
           ${GeographicLib_LIBRARIES} FIXTURES valley_tiles)
target_compile_definitions(geodata_test PRIVATE AEOSS_VALLEY_TILES="${valley_tiles}")
target_include_directories(geodata_test SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
