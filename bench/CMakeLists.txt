# Google Benchmark binaries, named BM_<stage>/<scene>/<width>x<height>. Run with
#   build/bench/aeoss_bench --benchmark_format=json --benchmark_out=out/bench.json
#   build/bench/sensor_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
add_executable(aeoss_bench stages_bench.cpp)
target_link_libraries(aeoss_bench PRIVATE aeoss_app benchmark::benchmark aeoss_options)
target_compile_definitions(aeoss_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Frames 2 + 3 on the shipped paths' first, middle and last frames, occlusion culling on
# and off, beside Embree on the same frames.
add_executable(aeoss_visibility_bench visibility_bench.cpp)
target_link_libraries(aeoss_visibility_bench PRIVATE aeoss_app benchmark::benchmark TBB::tbb aeoss_options)
target_compile_definitions(aeoss_visibility_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Embree primary visibility, packets against single rays, the cross-check's overhead.
add_executable(aeoss_raycast_bench raycast_bench.cpp)
target_link_libraries(aeoss_raycast_bench PRIVATE aeoss_app benchmark::benchmark TBB::tbb aeoss_options)
target_compile_definitions(aeoss_raycast_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Frame 4 against OpenCV's filter2D on the same kernel; frames written per second per format.
add_executable(sensor_bench sensor_bench.cpp)
target_link_libraries(sensor_bench PRIVATE aeoss_app benchmark::benchmark aeoss_options OpenCV::core_imgproc)
target_compile_definitions(sensor_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Batch runs at scale: manifest, KML, 100 000 objects, PNG levels, frames/s end to end.
add_executable(batch_bench batch_bench.cpp)
target_link_libraries(batch_bench PRIVATE aeoss_app benchmark::benchmark aeoss_options fmt::fmt)
target_compile_definitions(batch_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BUILD_TESTING)
  # Smoke runs, so the benchmarks cannot rot; timings are not checked here.
  add_test(NAME bench.smoke COMMAND aeoss_bench --benchmark_min_time=0.001 --benchmark_filter=.)
  add_test(NAME bench.visibility_smoke
           COMMAND aeoss_visibility_bench --benchmark_min_time=0.001 --benchmark_filter=middle)
  add_test(NAME bench.raycast_smoke
           COMMAND aeoss_raycast_bench --benchmark_min_time=0.001 --benchmark_filter=640x480)
endif()

# The speed-against-accuracy study: every variant timed and measured in one process
# (scripts/study.sh runs it in full and writes docs/performance.md; tests/study runs it
# reduced).
add_executable(aeoss_study study.cpp)
target_link_libraries(aeoss_study PRIVATE aeoss_app aeoss_oiio_peer aeoss_options OpenCV::core_imgproc TBB::tbb)
target_compile_definitions(aeoss_study PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Object Compiler: compile time and peak memory of the city block.
add_executable(scene_bench scene_bench.cpp)
target_link_libraries(scene_bench PRIVATE aeoss_scene benchmark::benchmark aeoss_options)
target_compile_definitions(scene_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BUILD_TESTING)
  add_test(NAME bench.scene_smoke COMMAND scene_bench --benchmark_min_time=0.001 --benchmark_filter=missile)
endif()

# The flight-path interpreter: 100 000 frames per iteration.
add_executable(aeoss_flight_bench flight_bench.cpp)
target_link_libraries(aeoss_flight_bench PRIVATE aeoss_flight aeoss_scene benchmark::benchmark aeoss_options)
target_compile_definitions(aeoss_flight_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BUILD_TESTING)
  add_test(NAME bench.flight_smoke COMMAND aeoss_flight_bench --benchmark_min_time=0.001)
  add_test(NAME bench.sensor_smoke COMMAND sensor_bench --benchmark_min_time=0.001 --benchmark_filter=.)
endif()

# Elevation models through GDAL: load time and peak memory at 1 M and 11 M grid nodes.
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE aeoss_scene GDAL::GDAL benchmark::benchmark aeoss_options)
# The cost of ground truth (`render --truth`) against a plain render, in one run.
add_executable(truth_bench truth_bench.cpp)
target_link_libraries(truth_bench PRIVATE aeoss_app benchmark::benchmark aeoss_options)
target_compile_definitions(truth_bench PRIVATE AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BUILD_TESTING)
  add_test(NAME bench.truth_smoke COMMAND truth_bench --benchmark_min_time=0.001)
endif()
