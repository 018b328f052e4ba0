# Shape-aware contact of GMLS bodies (issue 13, docs/shapes.md "Contact of shaped bodies"): two
# tilted ellipsoids that the radius-sphere check passes but whose shapes intersect exit 2 naming
# both particles' CSV lines and the shape gap; turned so that they are clear, the case passes; a
# gap below the cloud spacing is reported.
if(TARGET susp_gmls)
  set(_c ${CMAKE_CURRENT_SOURCE_DIR}/cases/gmls_geom_contact_overlap.ini)
  susp_cli_test(NAME gmls_geom_contact_overlap EXIT 2
                PATTERN "gmls_geom_contact_overlap.csv:2: particle overlaps .*gmls_geom_contact_overlap.csv:3: particle: their ellipsoid shapes .*shape gap -"
                ARGS check ${_c})
  susp_cli_test(NAME gmls_geom_contact_clear EXIT 0 PATTERN "gmls cloud +[0-9]+ points"
                ARGS check ${_c} --set particles.file=cases/gmls_geom_contact_clear.csv)
  # the unresolved-gap report (docs/shapes.md, "Gaps the cloud cannot resolve"): the settling
  # case's ellipsoid starts 0.05 above the floor, below the surface spacing h_s = h = 0.125
  susp_cli_test(NAME gmls_geom_contact_gap_warning EXIT 0
                PATTERN "gap of 0.05 at t = 0 is below the surface spacing h_s = 0.125"
                ARGS mobility ${CMAKE_CURRENT_SOURCE_DIR}/cases/gmls_geom_contact_settle.ini)
  # the container's wall (gmls.container = sphere) pushes bodies off by the shape gap; without
  # contact the body reaches it and the run stops with exit 3 (the step rejected down to the
  # floor); a body crossing it at the start is refused before any work (exit 2)
  set(_cc ${CMAKE_CURRENT_SOURCE_DIR}/cases/gmls_geom_contact_container.ini)
  add_test(NAME cli.gmls_geom_contact_container
           COMMAND /usr/bin/python3
                   ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_gmls_geom_contact_container.py
                   $<TARGET_FILE:susp> ${_cc} ${CMAKE_CURRENT_BINARY_DIR}/gmls_geom_contact_container)
  set_tests_properties(cli.gmls_geom_contact_container PROPERTIES LABELS "validation"
                       ENVIRONMENT "${SUSP_TEST_ENV}")
  susp_cli_test(NAME gmls_geom_contact_container_nocontact EXIT 3
                PATTERN "crosses the container wall .gmls.container.: gap"
                ARGS run ${_cc} --set scene.effects=rotation,external_force
                     --set time.max_halvings=3 --out ${CMAKE_CURRENT_BINARY_DIR}/gmls_container_nc)
  susp_cli_test(NAME gmls_geom_contact_container_cross EXIT 2
                PATTERN "gmls_geom_contact_container_cross.csv:2: particle: its ellipsoid shape .*crosses the container's wall"
                ARGS check ${_cc} --set particles.file=cases/gmls_geom_contact_container_cross.csv)
  # ... and counted in summary.json (backend.gmls.*) with the rebuild costs
  add_test(NAME cli.gmls_geom_gap_summary
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_gmls_geom_gap_summary.py
                   $<TARGET_FILE:susp> ${CMAKE_CURRENT_SOURCE_DIR}/cases/gmls_geom_contact_settle.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/gmls_geom_gap_summary)
  set_tests_properties(cli.gmls_geom_gap_summary PROPERTIES LABELS "validation"
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
