aeoss_test(scene_test SOURCES scene_test.cpp models_test.cpp polyhedron_test.cpp terrain_test.cpp priority_test.cpp LIBS aeoss_scene)
