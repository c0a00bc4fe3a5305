aeoss_test(scan_test SOURCES scan_test.cpp antialias_test.cpp occlusion_test.cpp ridge_wide_test.cpp
           LIBS aeoss_scan aeoss_scene aeoss_flight aeoss_illuminate)
