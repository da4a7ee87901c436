# End-to-end runs of the hemo-solve executable (label unit: they take seconds).
if(TARGET hemo-solve)
  add_test(NAME cli/bad_inputs_exit_2_with_one_line
           COMMAND ${CMAKE_COMMAND} -DSOLVER=$<TARGET_FILE:hemo-solve> -DCASES=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_cases
                   -DTABLE=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.txt -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bad_inputs.cmake)
  add_test(NAME cli/couette_end_to_end
           COMMAND ${CMAKE_COMMAND} -DSOLVER=$<TARGET_FILE:hemo-solve> -DCASE=${PROJECT_SOURCE_DIR}/cases/couette.json
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_couette -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake)
  set_tests_properties(cli/bad_inputs_exit_2_with_one_line cli/couette_end_to_end PROPERTIES LABELS "unit;cli")
  # Checkpoint and restart through hemo-solve, compared bit for bit by a small h5diff stand-in.
  add_executable(hemo-test-h5-equal cli/h5_equal.cpp)
  target_link_libraries(hemo-test-h5-equal PRIVATE hemo_hdf5)
  add_test(NAME cli/restart_bit_identical
           COMMAND ${CMAKE_COMMAND} -DSOLVER=$<TARGET_FILE:hemo-solve> -DEQUAL=$<TARGET_FILE:hemo-test-h5-equal>
                   -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/cli/restart/pulsatile_stenosis_cy.json
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_restart -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.cmake)
  set_tests_properties(cli/restart_bit_identical PROPERTIES LABELS "unit;cli" TIMEOUT 120)
  # SIGTERM and SIGINT sent to a running hemo-solve (bit-for-bit continuation: tests/unit/restart).
  add_test(NAME cli/interrupt_checkpoints_and_restarts
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_interrupt.sh $<TARGET_FILE:hemo-solve>
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt/long_couette.json ${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt)
  set_tests_properties(cli/interrupt_checkpoints_and_restarts PROPERTIES LABELS "unit;cli" TIMEOUT 120)
  # Full disks of sizes that fill them during each output file in turn, and a --force rerun (docs/outputs.md).
  add_test(NAME cli/full_disk_leaves_no_partial_results
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_full_disk.sh $<TARGET_FILE:hemo-solve>
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/full_disk/stenosis_pictures.json
                   ${PROJECT_SOURCE_DIR}/cases/poiseuille.json ${CMAKE_CURRENT_BINARY_DIR}/cli_full_disk)
  set_tests_properties(cli/full_disk_leaves_no_partial_results PROPERTIES LABELS "unit;cli" TIMEOUT 300)
endif()

# A bounded libFuzzer run of the case reader (scripts/fuzz.sh, 30 s plus about a minute of clang compiles the first
# time). It needs clang++ with the libFuzzer runtime, which the Debian build dependencies do not include: without
# it the script installs nothing (HEMO_FUZZ_INSTALL=0) and exits 77, reported by ctest as skipped, with the reason
# in the output. Label fuzz only, so the sanitizer job (ctest -L unit) leaves it out. The corpus lives in this
# build tree and grows from run to run.
add_test(NAME fuzz/case_reader_30s
         COMMAND ${CMAKE_COMMAND} -E env HEMO_FUZZ_INSTALL=0 HEMO_FUZZ_BUILD=${CMAKE_CURRENT_BINARY_DIR}/fuzz
                 bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 30)
set_tests_properties(fuzz/case_reader_30s PROPERTIES LABELS "fuzz" SKIP_RETURN_CODE 77 TIMEOUT 600)
