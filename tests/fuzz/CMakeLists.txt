# libFuzzer targets (AEOSS_FUZZ=ON, clang, see docs/fuzzing.md) — or, in the normal
# builds, the same entry points run over corpus/<target>/ and regressions/<target>/ by
# ctest (fuzz.replay.<target>), so every kept input is checked by every build.
set(aeoss_fuzz_targets scene flight_path grid csv_track kml_track dem footprints mesh)
set(aeoss_fuzz_libs_scene aeoss_scene)
set(aeoss_fuzz_libs_flight_path aeoss_flight aeoss_scene)
set(aeoss_fuzz_libs_grid aeoss_scene)
set(aeoss_fuzz_libs_csv_track aeoss_flight)
set(aeoss_fuzz_libs_kml_track aeoss_flight)
set(aeoss_fuzz_libs_dem aeoss_scene)
set(aeoss_fuzz_libs_footprints aeoss_scene)
set(aeoss_fuzz_libs_mesh aeoss_scene)

if(AEOSS_FUZZ)
  add_custom_target(aeoss_fuzzers)
endif()
foreach(t IN LISTS aeoss_fuzz_targets)
  if(AEOSS_FUZZ)
    set(exe fuzz_${t})
    add_executable(${exe} fuzz_${t}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(aeoss_fuzzers ${exe})
  else()
    set(exe fuzz_replay_${t})
    add_executable(${exe} fuzz_${t}.cpp fuzz_replay.cpp)
    add_test(NAME fuzz.replay.${t}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  target_link_libraries(${exe} PRIVATE aeoss_options ${aeoss_fuzz_libs_${t}})
  target_compile_definitions(${exe} PRIVATE AEOSS_FUZZ_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
