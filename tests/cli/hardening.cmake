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

# Item 11: summary.json keys (diagnostics.min_gap always present, solver.solves, timers).
if(SUSP_PYTHON)
  set(_sk ${SUSP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/summary_keys.py $<TARGET_FILE:susp>)
  add_test(NAME cli.summary_keys_periodic
           COMMAND ${_sk} ${CMAKE_CURRENT_SOURCE_DIR}/cases/fcm_default_planner.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/summary_keys_periodic number
                   --set scene.effects=external_force --set time.steps=6)
  add_test(NAME cli.summary_keys_channel
           COMMAND ${_sk} ${CMAKE_CURRENT_SOURCE_DIR}/cases/channel_couette_centre.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/summary_keys_channel null
                   --set scene.effects=rotation --set time.steps=2 --set fcm.points_per_radius=2)
  set_tests_properties(cli.summary_keys_periodic cli.summary_keys_channel PROPERTIES
                       LABELS unit ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
