# Issue 12: the particle stress of seed eqs. 2.1.19-2.1.21 and the relative viscosity (eq. 2.2.5)
# in run.h5 and summary.json (docs/output.md), checked on a run: one sphere in a Couette channel
# against Einstein's dilute limit, the means against the frames.
if(SUSP_PYTHON)
  add_test(NAME cli.particle_stress_summary
           COMMAND ${SUSP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/particle_stress.py
                   $<TARGET_FILE:susp> ${CMAKE_CURRENT_SOURCE_DIR}/cases/channel_couette_centre.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/particle_stress_summary
                   --set time.steps=2 --set time.output_every=1 --set fcm.points_per_radius=2)
  set_tests_properties(cli.particle_stress_summary PROPERTIES LABELS validation
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
# The lubrication part of the particle stress (seed eq. 2.1.17) on its own, checked on a squeezed
# pair by the symmetry of the configuration.
if(SUSP_PYTHON)
  add_test(NAME cli.lubric_particle_stress_split
           COMMAND ${SUSP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/particle_stress_lub.py
                   $<TARGET_FILE:susp> ${CMAKE_CURRENT_SOURCE_DIR}/cases/lubric_stress_pair.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/lubric_particle_stress_split)
  set_tests_properties(cli.lubric_particle_stress_split PROPERTIES LABELS validation
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
