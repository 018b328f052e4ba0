# Step acceptance and the shipped cases (issue 10; docs/time_stepping.md). The C tests in this
# folder (test_*.c) are added by tests/CMakeLists.txt; these run `susp`.
set(S ${CMAKE_CURRENT_SOURCE_DIR})
set(SUSP_EXE $<TARGET_FILE:susp>)
function(susp_stability_test name)
  add_test(NAME stability.${name} COMMAND bash ${ARGN})
  set_tests_properties(stability.${name} PROPERTIES LABELS "stability" ENVIRONMENT "${SUSP_TEST_ENV}")
endfunction()
susp_stability_test(pass_through ${S}/pass_through.sh ${SUSP_EXE})
susp_stability_test(wall_start ${S}/wall_start.sh ${SUSP_EXE})
susp_stability_test(dt_floor_clean_checkpoint ${S}/overlap_floor.sh ${SUSP_EXE})
susp_stability_test(overlap_hint ${S}/hint.sh ${SUSP_EXE})
susp_stability_test(restart_after_rejection ${S}/restart_rejection.sh ${SUSP_EXE} ${S}/cases/approach.ini 4 2)
susp_stability_test(restart_after_rejection_fcm ${S}/restart_rejection.sh ${SUSP_EXE}
                    ${S}/cases/fcm_approach.ini 6 5)
# Issue 12: a step too large for the contact stiffness / lubrication time scale is rejected
susp_stability_test(lubric_step_rejection ${S}/lubric_rejection.sh ${SUSP_EXE}
                    ${S}/cases/fcm_approach.ini)
# The controller decides alike on every rank (rejections, halvings, the cap's pair search).
add_test(NAME stability.mpi_ranks_agree_rejection
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cli/mpi_ranks.sh ${SUSP_EXE} ${MPIEXEC_EXECUTABLE}
                 ${S}/cases/approach.ini 4)
set_tests_properties(stability.mpi_ranks_agree_rejection PROPERTIES LABELS "mpi;stability"
                     PROCESSORS 2 ENVIRONMENT "${SUSP_TEST_ENV}")

# Every shipped case: to the end with its own settings (slow; each under 20 minutes), and a
# shortened form in the default suite. Steps of the short forms: a few hundred for the self
# backend, fewer for FCM (seconds per step).
set(CASES ${CMAKE_SOURCE_DIR}/cases)
set(short_couette_channel_contacts 300)
set(short_cloud_cylinder_oscillating 300)
set(short_plug_poiseuille_oscillating 200)
set(short_default 20)
set(short_fcm_channel_couette_sphere 3)
set(short_gmls_sphere_shear 0) # a mobility case (steps = 0): the short form coarsens the cloud
set(shortset_gmls_sphere_shear gmls.points_per_side=8)
set(short_gmls_settling 0)
set(shortset_gmls_settling gmls.points_per_side=8)
set(short_gmls_spheroid_shear 0)
set(shortset_gmls_spheroid_shear gmls.points_per_side=8)
set(short_gmls_pipe_sphere 0) # issue 13: the pipe domain and a mesh body
set(shortset_gmls_pipe_sphere gmls.points_per_side=8)
set(short_gmls_mesh_body 0)
set(shortset_gmls_mesh_body gmls.points_per_side=8)
set(short_gmls_constriction 0) # issue 13: a closed vessel with a waist (gmls.container)
set(shortset_gmls_constriction gmls.points_per_side=8)
set(short_gmls_spheroid_jeffery 2) # issue 13: a moving body (local rebuilds), 2 steps at N = 8
set(shortset_gmls_spheroid_jeffery gmls.points_per_side=8)
# the seed-chapter cases with lubrication (issue 12): one step, with the cheap twin numbers
# (15-40 s wall on the loaded shared machine, ~5 s CPU); ch6 (two sphere-wall tables, 33
# spheres: 110 s wall) runs only in full (slow)
foreach(c ch2_shear_collision ch4_cloud_oscillating_couette)
  set(short_${c} 1)
  set(shortset_${c} fcm.lubrication_series_terms=60)
endforeach()
set(cases_run couette_channel_contacts cloud_cylinder_oscillating plug_poiseuille_oscillating
    default fcm_channel_couette_sphere ch2_shear_collision ch4_cloud_oscillating_couette
    ch6_bidisperse_channel)
if(TARGET susp_gmls)
  list(APPEND cases_run gmls_sphere_shear gmls_settling gmls_spheroid_shear gmls_pipe_sphere
       gmls_spheroid_jeffery gmls_constriction)
  if(SUSP_WITH_MESH)
    list(APPEND cases_run gmls_mesh_body)
  endif()
endif()
foreach(c ${cases_run})
  set(extra)
  if(DEFINED shortset_${c})
    set(extra --set ${shortset_${c}})
  endif()
  if(DEFINED short_${c})
    susp_stability_test(case_${c}_short ${S}/run_case.sh ${SUSP_EXE} ${CASES}/${c}.ini --set
                        time.steps=${short_${c}} ${extra})
  endif()
  add_test(NAME slow.case_${c} COMMAND bash ${S}/run_case.sh ${SUSP_EXE} ${CASES}/${c}.ini)
  set_tests_properties(slow.case_${c} PROPERTIES LABELS "slow;stability" TIMEOUT 1200
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endforeach()

# GMLS hard case from the command line: two spheres 0.1 a apart and one 0.05 a from a wall at a
# coarse spacing, iterative solve (issue 11; docs/gmls_stokes_validation.md).
if(TARGET susp_gmls AND TARGET susp_trilinos_bridge)
  susp_stability_test(gmls_stokes_near_contact_cli ${S}/gmls_near_contact.sh ${SUSP_EXE})
endif()
# The spheroid case (gmls.body_shape = ellipsoid, quaternion orientation) against the exact
# Omega_x = 1/2 at 45 deg and Jeffery's ordering (docs/gmls_stokes_validation.md).
if(TARGET susp_gmls)
  susp_stability_test(gmls_spheroid_case ${S}/gmls_spheroid_case.sh ${SUSP_EXE}
                      ${CMAKE_SOURCE_DIR}/cases/gmls_spheroid_shear.ini)
endif()
