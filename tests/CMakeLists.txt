# Tests mirror src/: one Catch2 executable per stage folder, each test case registered
# with ctest by catch_discover_tests. Whole-scene cases live in tests/cases/<case>/.
include(Catch)

add_library(aeoss_catch_main STATIC catch_main.cpp)
target_link_libraries(aeoss_catch_main PUBLIC Catch2::Catch2)
target_compile_definitions(aeoss_catch_main PUBLIC
  AEOSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AEOSS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")

# aeoss_test(NAME SOURCES... LIBS libs... [FIXTURES fixtures...]): FIXTURES names ctest
# fixtures every test case of the executable requires.
function(aeoss_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;FIXTURES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE aeoss_catch_main aeoss_options ${T_LIBS})
  set(properties ENVIRONMENT "AEOSS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(T_FIXTURES)
    list(APPEND properties FIXTURES_REQUIRED "${T_FIXTURES}")
  endif()
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES ${properties})
endfunction()

add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(flight)
add_subdirectory(illuminate)
add_subdirectory(view)
add_subdirectory(scan)
add_subdirectory(sensor)
add_subdirectory(raycast)
add_subdirectory(output)
add_subdirectory(app)
add_subdirectory(analysis)
add_subdirectory(study)
add_subdirectory(fuzz)
