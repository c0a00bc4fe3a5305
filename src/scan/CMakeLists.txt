add_library(aeoss_scan STATIC scan.cpp)
target_link_libraries(aeoss_scan PUBLIC aeoss_view)
# No fused multiply-adds: the element loops' instruction-set clones (AVX-512 has FMA)
# compute the same values as the default path.
target_compile_options(aeoss_scan PRIVATE -ffp-contract=off)
