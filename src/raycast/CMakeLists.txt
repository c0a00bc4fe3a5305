add_library(aeoss_raycast STATIC raycast.cpp packet_cast.cpp embree_geometry.cpp visibility_compare.cpp
            flicker.cpp)
target_link_libraries(aeoss_raycast PUBLIC aeoss_core PRIVATE embree TBB::tbb)
