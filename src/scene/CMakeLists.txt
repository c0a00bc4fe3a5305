# The Object Compiler and the model book: one file per page in models/.
add_library(aeoss_scene STATIC
  scene.cpp solid_builder.cpp model_book.cpp shapes.cpp skeleton.cpp terrain.cpp terrain_levels.cpp priority.cpp dem.cpp footprints.cpp
  models/box_building.cpp models/gable_roof_building.cpp models/hip_roof_building.cpp
  models/tank.cpp models/dome.cpp models/pad.cpp models/road.cpp models/sign.cpp
  models/lattice_tower.cpp models/missile_launcher.cpp models/letter.cpp models/prism.cpp
  models/polyhedron.cpp models/mesh.cpp)
target_link_libraries(aeoss_scene PUBLIC aeoss_core PRIVATE ${GeographicLib_LIBRARIES} GDAL::GDAL assimp::assimp)
target_include_directories(aeoss_scene SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
