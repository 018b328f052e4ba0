# Fuzz targets of the case-file parser and the CSV particle reader (issue 10).
# - Always: replay executables (any compiler) that run each target on its committed corpus
#   (tests/fuzz/corpus/<target>/), as unit tests: the seeds and every crash found so far.
# - With -DSUSP_FUZZ=ON (clang, e.g. CC=clang): libFuzzer executables fuzz_<target>, which
#   scripts/fuzz.sh runs (scripts/run-tests.sh for a short while when SUSP_CI_FUZZ=1).
set(SUSP_FUZZ_TARGETS case_file particles_csv)
foreach(t ${SUSP_FUZZ_TARGETS})
  add_executable(fuzz_replay_${t} fuzz_${t}.c fuzz_common.c replay_main.c)
  target_compile_options(fuzz_replay_${t} PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(fuzz_replay_${t} PRIVATE susp_common)
  add_test(NAME fuzz.replay_${t}
           COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.replay_${t} PROPERTIES LABELS unit ENVIRONMENT "${SUSP_TEST_ENV}"
                       PASS_REGULAR_EXPRESSION "replay: [1-9][0-9]* inputs, 0 unreadable")
  if(SUSP_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.c fuzz_common.c)
    target_compile_options(fuzz_${t} PRIVATE ${SUSP_WARNINGS})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE susp_common)
  endif()
endforeach()
