aeoss_test(view_test SOURCES projection_test.cpp LIBS aeoss_view aeoss_scan aeoss_scene aeoss_illuminate)
