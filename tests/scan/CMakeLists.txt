aeoss_test(scan_test SOURCES scan_test.cpp antialias_test.cpp LIBS aeoss_scan)
