aeoss_test(view_test SOURCES projection_test.cpp priority_units_test.cpp terrain_cull_test.cpp
           view_volume_test.cpp plan_index_test.cpp
           LIBS aeoss_view aeoss_scan aeoss_scene aeoss_illuminate aeoss_flight)
