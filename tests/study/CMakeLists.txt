# The speed-against-accuracy study in its reduced form (small images, few frames, one
# repetition), so that the study and its chart script cannot rot. The driver checks
# what must hold on any machine (anti-aliasing and more rays lower the error, culling
# keeps no more faces, vertex normals beat flat facets, the peers filter as Frame 4
# does) and fails otherwise; the chart script then must turn its results into every
# chart and the page (--check-structure: the findings' premises rest on timings, which a
# reduced run on a shared machine does not settle; scripts/study.sh checks them on the
# full study with --check). The driver is built with the benchmarks (AEOSS_BENCH).
if(AEOSS_BENCH)
  set(study_out ${CMAKE_CURRENT_BINARY_DIR}/quick)
  add_test(NAME study.quick COMMAND aeoss_study --quick --out ${study_out})
  set_tests_properties(study.quick PROPERTIES FIXTURES_SETUP study_results TIMEOUT 600)
  add_test(NAME study.charts
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/study_charts.py
                   --results ${study_out}/results.json --charts ${study_out}/charts
                   --doc ${study_out}/performance.md --check-structure)
  set_tests_properties(study.charts PROPERTIES FIXTURES_REQUIRED study_results)
endif()
