# GMLS Stokes backend from the command line (issue 11): `susp check` describes the cloud and the
# system, a failed iterative solve exits 3, and `susp run` writes the fluid field on the cloud.
if(TARGET susp_gmls)
  # one line each (the patterns match a line): cloud, system, memory
  foreach(_w cloud system memory)
    if(_w STREQUAL cloud)
      set(_p "gmls cloud +887 points: 452 fluid .*, 384 wall, 51 on body 0")
    elseif(_w STREQUAL system)
      set(_p "gmls system +3555 unknowns .*nonzeros <= [0-9]+ \\(estimate")
    else()
      set(_p "gmls memory about [0-9]+ MiB")
    endif()
    susp_cli_test(NAME gmls_check_${_w} EXIT 0 PATTERN "${_p}"
                  ARGS check ${CMAKE_SOURCE_DIR}/cases/gmls_sphere_shear.ini
                       --set gmls.points_per_side=8)
  endforeach()
  # the spherical container (gmls.container = sphere) and the triply periodic box (Hasimoto
  # frame, gmls.walls = domain with a periodic-kind domain) from a case; a container with box
  # walls is refused naming the key
  set(_settle ${CMAKE_SOURCE_DIR}/cases/gmls_settling.ini)
  susp_cli_test(NAME gmls_container_check EXIT 0
                PATTERN "gmls cloud +[0-9]+ points: [0-9]+ fluid .*, [0-9]+ wall, [0-9]+ on body 0"
                ARGS check ${_settle} --set gmls.walls=domain --set gmls.container=sphere
                     --set gmls.points_per_side=8)
  susp_cli_test(NAME gmls_container_mobility EXIT 0 PATTERN "\"velocity\""
                ARGS mobility ${_settle} --set gmls.walls=domain --set gmls.container=sphere
                     --set gmls.points_per_side=8 --set gmls.order=2)
  susp_cli_test(NAME gmls_container_walls EXIT 2 PATTERN "gmls.walls.*replaces the box's walls"
                ARGS check ${_settle} --set gmls.container=sphere)
  susp_cli_test(NAME gmls_periodic_mobility EXIT 0 PATTERN "\"velocity\""
                ARGS mobility ${_settle} --set gmls.walls=domain --set gmls.points_per_side=8
                     --set gmls.order=2)
  # gmls.max_condition reaches the Stokes fits: a limit below the fits' condition estimates
  # (about 3e2 at N = 8) is an input error naming the target point and what to change
  susp_cli_test(NAME gmls_stokes_max_condition EXIT 2
                PATTERN "GMLS stencil at target [0-9]+ .*badly conditioned: estimated cond = [0-9.e+]+ > 50"
                ARGS mobility ${CMAKE_SOURCE_DIR}/cases/gmls_sphere_shear.ini
                     --set gmls.points_per_side=8 --set gmls.max_condition=50)
  add_test(NAME cli.gmls_stokes_fields
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_stokes_fields.sh $<TARGET_FILE:susp>
                   ${CMAKE_SOURCE_DIR}/cases/gmls_sphere_shear.ini)
  set_tests_properties(cli.gmls_stokes_fields PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
if(TARGET susp_trilinos_bridge)
  add_test(NAME cli.gmls_stokes_solver_failure
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_stokes_failure.sh $<TARGET_FILE:susp>
                   ${CMAKE_SOURCE_DIR}/cases/gmls_sphere_shear.ini)
  set_tests_properties(cli.gmls_stokes_solver_failure PROPERTIES LABELS "unit"
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
