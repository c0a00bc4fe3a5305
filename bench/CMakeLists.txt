# Google Benchmark binaries, named BM_<stage>/<scene>/<width>x<height>. Run with
#   build/bench/aeoss_bench --benchmark_format=json --benchmark_out=out/bench.json
add_executable(aeoss_bench stages_bench.cpp)
target_link_libraries(aeoss_bench PRIVATE aeoss_app benchmark::benchmark aeoss_options)
target_compile_definitions(aeoss_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Embree primary visibility, packets against single rays, the cross-check's overhead.
add_executable(aeoss_raycast_bench raycast_bench.cpp)
target_link_libraries(aeoss_raycast_bench PRIVATE aeoss_app benchmark::benchmark TBB::tbb aeoss_options)
target_compile_definitions(aeoss_raycast_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BUILD_TESTING)
  # A smoke run, so the benchmarks cannot rot; timings are not checked here.
  add_test(NAME bench.smoke COMMAND aeoss_bench --benchmark_min_time=0.001 --benchmark_filter=.)
  add_test(NAME bench.raycast_smoke
           COMMAND aeoss_raycast_bench --benchmark_min_time=0.001 --benchmark_filter=640x480)
endif()
