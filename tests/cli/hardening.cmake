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

# Item 5: resolution guards. The issue's under-resolved single sphere (Hasimoto -0.0382):
# points_per_radius 0.5 gave -0.1735, grid_spacing 2.5 gave -1.079, 1 point per radius 11 % off;
# all exited 0. Now exit 2 before any work, naming the key.
susp_cli_test(NAME fcm_resolution_half_point EXIT 2
              PATTERN "key 'fcm.points_per_radius'.*0.6 points per radius.*meaningless"
              ARGS run cases/single_sphere.ini --set fcm.points_per_radius=0.5)
susp_cli_test(NAME fcm_resolution_spacing EXIT 2
              PATTERN "key 'fcm.grid_spacing'.*0.4 points per radius.*meaningless"
              ARGS run cases/single_sphere.ini --set fcm.grid_spacing=2.5)
susp_cli_test(NAME fcm_resolution_one_point EXIT 2
              PATTERN "key 'fcm.points_per_radius'.*1 points per radius.*predicted error 0.1"
              ARGS check cases/single_sphere.ini --set fcm.points_per_radius=1)
# 12800^3 passed check and failed in run with exit 1: now an input error naming the memory.
susp_cli_test(NAME fcm_resolution_memory EXIT 2
              PATTERN "grid 12800 x 12800 x 12800 needs about .* GiB.*MemAvailable"
              ARGS check cases/single_sphere.ini --set fcm.grid_spacing=0.00078125)
# A channel with 32767 Chebyshev points hung in set-up: now refused in check.
susp_cli_test(NAME fcm_resolution_chebyshev EXIT 2
              PATTERN "key 'fcm.chebyshev_points'.*32767 Chebyshev points: more than 4 times"
              ARGS run cases/channel_couette_centre.ini --set fcm.chebyshev_points=32767)
# Rotation at 1.6 points per radius: Omega predicted 4e-2 (table), above the default 1e-2.
susp_cli_test(NAME fcm_resolution_warns EXIT 0
              PATTERN "warning: FCM predicted relative error .* above fcm.max_predicted_error"
              ARGS check cases/single_sphere.ini --set fcm.points_per_radius=1.5
                   --set scene.effects=external_force,rotation)
# `susp check` on the default case prints grid size, memory and predicted error.
susp_cli_test(NAME check_default_grid EXIT 0 PATTERN "fcm grid +60 x 60 x 60 = .* 3 points per radius"
              ARGS check ../../cases/default.ini)
susp_cli_test(NAME check_default_memory EXIT 0 PATTERN "fcm memory about [0-9.]+ MiB"
              ARGS check ../../cases/default.ini)
susp_cli_test(NAME check_default_error EXIT 0
              PATTERN "fcm error +predicted relative error of the particle velocities [0-9.e+-]+ "
              ARGS check ../../cases/default.ini)
susp_cli_test(NAME check_default_cost EXIT 0 PATTERN "fcm cost +about [0-9.e+-]+ s per step"
              ARGS check ../../cases/default.ini)
