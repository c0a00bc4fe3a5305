add_library(aeoss_scan STATIC scan.cpp)
target_link_libraries(aeoss_scan PUBLIC aeoss_view)
