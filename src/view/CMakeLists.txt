add_library(aeoss_view STATIC view.cpp)
target_link_libraries(aeoss_view PUBLIC aeoss_illuminate)
