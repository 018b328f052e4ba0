# Runs: restart is bit-exact, 1 and 2 ranks agree, a run-time failure gives exit 3 and a
# usable checkpoint.
set(C ${CMAKE_CURRENT_SOURCE_DIR}/cases)
add_test(NAME cli.restart_exact
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_exact.sh $<TARGET_FILE:susp> ${C}/contacts.ini)
set_tests_properties(cli.restart_exact PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
add_test(NAME cli.mpi_ranks_agree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh $<TARGET_FILE:susp> ${MPIEXEC_EXECUTABLE}
                 ${C}/contacts.ini 300)
set_tests_properties(cli.mpi_ranks_agree PROPERTIES LABELS "mpi" PROCESSORS 2 ENVIRONMENT "${SUSP_TEST_ENV}")
add_test(NAME cli.runtime_failure_checkpoint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_failure.sh $<TARGET_FILE:susp> ${C}/wall_cross.ini)
set_tests_properties(cli.runtime_failure_checkpoint PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
add_test(NAME cli.hdf5_particle_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_input.sh $<TARGET_FILE:susp> ${C}/contacts.ini)
set_tests_properties(cli.hdf5_particle_input PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
# FCM with rotation and the stresslet CG (warm-started): a restart continues bit for bit.
# FFTW_ESTIMATE plans (the case sets fcm.fft_planner): FFTW_MEASURE picks plans by timing, so two
# processes may round differently.
add_test(NAME cli.restart_exact_fcm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_exact.sh $<TARGET_FILE:susp> ${C}/fcm_settling.ini)
set_tests_properties(cli.restart_exact_fcm PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
add_test(NAME cli.mobility_json
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mobility_json.sh $<TARGET_FILE:susp> ${C}/single_sphere.ini)
set_tests_properties(cli.mobility_json PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")

# GMLS Stokes through the Trilinos bridge equals the direct solve (1 and 2 ranks).
if(TARGET susp_trilinos_bridge)
  add_test(NAME cli.gmls_stokes_iterative
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_stokes_iterative.sh $<TARGET_FILE:susp>
                   ${CMAKE_SOURCE_DIR}/cases/gmls_sphere_shear.ini)
  set_tests_properties(cli.gmls_stokes_iterative PROPERTIES LABELS "validation;mpi"
                       ENVIRONMENT "${SUSP_TEST_ENV}")
  # the coordinate partition in the Hasimoto frame (triply periodic), 2 ranks against UMFPACK
  add_test(NAME cli.gmls_stokes_partition_periodic
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_stokes_partition_periodic.sh
                   $<TARGET_FILE:susp> ${CMAKE_SOURCE_DIR}/cases/crossval_periodic_sphere.ini)
  set_tests_properties(cli.gmls_stokes_partition_periodic PROPERTIES LABELS "validation;mpi"
                       PROCESSORS 2 ENVIRONMENT "${SUSP_TEST_ENV}")
endif()

# Checkpoint on 1 rank, continue on 2: the 1-rank run's state to round-off (FCM with rotation,
# stresslets and contact; measured 8.9e-16 in the positions on 2026-12-17).
add_test(NAME cli.restart_other_ranks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_ranks.sh $<TARGET_FILE:susp>
                 ${C}/fcm_settling.ini)
set_tests_properties(cli.restart_other_ranks PROPERTIES LABELS "mpi" PROCESSORS 2
                     ENVIRONMENT "${SUSP_TEST_ENV}")
