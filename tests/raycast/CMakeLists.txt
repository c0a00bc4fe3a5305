aeoss_test(raycast_test SOURCES raycast_test.cpp visibility_compare_test.cpp packet_cast_test.cpp
           LIBS aeoss_raycast aeoss_scan aeoss_scene aeoss_flight aeoss_illuminate TBB::tbb)
# The failure catalog, tests/cases/<case>/: each case's verdict through the comparison.
aeoss_test(catalog_test SOURCES catalog_test.cpp LIBS aeoss_app)
