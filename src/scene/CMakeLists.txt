add_library(aeoss_scene STATIC
  scene.cpp solid_builder.cpp model_book.cpp
  models/box.cpp models/box_building.cpp models/pad.cpp)
target_link_libraries(aeoss_scene PUBLIC aeoss_core PRIVATE ${GeographicLib_LIBRARIES})
target_include_directories(aeoss_scene SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
