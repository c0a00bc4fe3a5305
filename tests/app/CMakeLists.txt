aeoss_test(app_test SOURCES end_to_end_test.cpp frames_test.cpp hard_cases_test.cpp crosscheck_test.cpp
           batch_test.cpp named_choices_test.cpp frame_batch_test.cpp terrain_levels_test.cpp LIBS aeoss_app CLI11::CLI11)

# The command line: bad input gives one line naming file:line:column and the key, exit
# code 3, and no output folder.
add_test(NAME cli.bad_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors_test.sh $<TARGET_FILE:aeoss>
                 ${PROJECT_SOURCE_DIR}/tests)

# `aeoss crosscheck`: --fail-below and its exit codes.
add_test(NAME cli.crosscheck
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck_cli_test.sh $<TARGET_FILE:aeoss>
                 ${PROJECT_SOURCE_DIR}/tests/cases)

# The Slurm job-array script: its chunk commands, run locally, match a single run.
add_test(NAME cli.slurm_chunks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})

# A real one-node Slurm (munged, slurmctld, slurmd on localhost): the submitted array and
# assembly match a single run. Exit 77 (ctest: Skipped, with the reason) only where the
# machine will not run the daemons; a missing package is a failure.
add_test(NAME cli.slurm_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.slurm_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# A killed render, resumed, gives the uninterrupted run's bytes.
add_test(NAME cli.resume_after_kill
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_kill_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})

# The exactly degenerate cases: the eye exactly in the planes, from `aeoss path`.
add_test(NAME cli.degenerate_cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/degenerate_cases_test.sh $<TARGET_FILE:aeoss>
                 ${PROJECT_SOURCE_DIR}/tests/cases)

# SIGINT / SIGTERM mid-run: exit 130 / 143, the manifest of complete frames, no
# temporaries; --resume then matches an uninterrupted run.
add_test(NAME cli.signals
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})

# A real full disk (a 3 MiB tmpfs; root only, skipped otherwise).
add_test(NAME cli.disk_full
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.disk_full PROPERTIES SKIP_RETURN_CODE 77)

# The bad-input catalog (tests/app/bad_inputs/catalog.txt): each case one located line,
# its exit code, nothing on stdout, nothing written.
add_test(NAME cli.bad_input_catalog
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_catalog.py $<TARGET_FILE:aeoss>)

# OpenImageIO and its module are loaded by a run that uses them, not by a PNG render.
add_test(NAME cli.image_codec_on_use
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/image_codec_test.sh $<TARGET_FILE:aeoss> ${PROJECT_SOURCE_DIR})
