# Issue 10, items 5, 7, 11 (reliability): resolution guards, deterministic default FFT plans,
# summary.json keys. Item 6 (SIGKILL) is in output.cmake.
if(SUSP_PYTHON)
  add_test(NAME cli.fcm_default_deterministic
           COMMAND ${SUSP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/same_positions.py
                   $<TARGET_FILE:susp> ${CMAKE_CURRENT_SOURCE_DIR}/cases/fcm_default_planner.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/fcm_default_deterministic)
  set_tests_properties(cli.fcm_default_deterministic PROPERTIES LABELS unit
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
