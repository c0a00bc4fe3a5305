add_library(aeoss_scan STATIC coverage.cpp assemble.cpp expand.cpp)
target_link_libraries(aeoss_scan PUBLIC aeoss_view)
