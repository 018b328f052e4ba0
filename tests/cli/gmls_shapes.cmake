# GMLS body shapes and domains from case files (issue 13): every shape of common/shape.h through
# gmls.body_shape; a value that makes no body, or a mesh that cannot be read, exits 2 naming the
# file, the line and the key; the shipped mesh case runs.
if(TARGET susp_gmls)
  set(C ${CMAKE_CURRENT_SOURCE_DIR}/cases)
  susp_cli_test(NAME gmls_body_torus_radii EXIT 2
                PATTERN "gmls_body_torus_radii.ini:14: key 'gmls.body_torus': .*ring torus"
                ARGS check ${C}/gmls_body_torus_radii.ini)
  susp_cli_test(NAME gmls_body_capsule_radius EXIT 2
                PATTERN "gmls_body_capsule_radius.ini:13: key 'gmls.body_capsule': .*radius"
                ARGS check ${C}/gmls_body_capsule_radius.ini)
  susp_cli_test(NAME gmls_body_exponent EXIT 2
                PATTERN "gmls_body_exponent.ini:13: key 'gmls.body_exponent' .*out of range \\[2, 1000\\]"
                ARGS check ${C}/gmls_body_exponent.ini)
  susp_cli_test(NAME gmls_body_mesh_unset EXIT 2
                PATTERN "gmls_body_mesh_unset.ini:12: key 'gmls.body_shape': .*needs gmls.body_mesh"
                ARGS check ${C}/gmls_body_mesh_unset.ini)
  # each analytic shape builds its cloud (`susp check`: surface points on body 0)
  foreach(_s superellipsoid capsule torus)
    susp_cli_test(NAME gmls_body_${_s}_check EXIT 0
                  PATTERN "gmls cloud +[0-9]+ points: .*, [0-9]+ on body 0"
                  ARGS check ${CMAKE_SOURCE_DIR}/cases/gmls_mesh_body.ini --set gmls.body_shape=${_s}
                       --set gmls.points_per_side=8)
  endforeach()
  if(SUSP_WITH_MESH)
    # the mesh path is joined to the case file's folder (the message shows the joined path)
    susp_cli_test(NAME gmls_body_mesh_missing EXIT 2
                  PATTERN "gmls_body_mesh_missing.ini:13: key 'gmls.body_mesh': .*cases/no_such_mesh.stl.*cannot read"
                  ARGS check ${C}/gmls_body_mesh_missing.ini)
    # the shipped mesh case: a 2:1:1 ellipsoid from cases/meshes/ settling in the closed box
    susp_cli_test(NAME gmls_mesh_body EXIT 0 PATTERN "\"velocity\""
                  ARGS mobility ${CMAKE_SOURCE_DIR}/cases/gmls_mesh_body.ini)
  endif()
endif()
# The pipe domain (gmls.container = pipe, docs/gmls_domains.md): the cloud is described, and a pipe that does not fit, one with box walls or
# with a moving-wall flow is refused naming the key.
if(TARGET susp_gmls)
  set(_pipe ${CMAKE_SOURCE_DIR}/cases/gmls_pipe_sphere.ini)
  susp_cli_test(NAME gmls_pipe_check EXIT 0
                PATTERN "gmls cloud +[0-9]+ points: [0-9]+ fluid .*, 400 wall, [0-9]+ on body 0"
                ARGS check ${_pipe} --set gmls.points_per_side=8)
  # (the case itself runs in stability.case_gmls_pipe_sphere_short, N = 8, and slow.case_*)
  susp_cli_test(NAME gmls_pipe_radius EXIT 2
                PATTERN "gmls.container_radius.*does not fit the domain's cross-section"
                ARGS check ${_pipe} --set gmls.container_radius=0.6)
  susp_cli_test(NAME gmls_pipe_walls EXIT 2 PATTERN "gmls.walls.*pipe replaces the box's walls"
                ARGS check ${_pipe} --set gmls.walls=all)
  susp_cli_test(NAME gmls_pipe_flow EXIT 2 PATTERN "flow.kind.*pipe has its wall at rest"
                ARGS check ${_pipe} --set flow.kind=linear)
endif()
# 1 and 2 ranks agree for the pipe (zero-flux superposition) and a mesh body
if(TARGET susp_gmls)
  add_test(NAME cli.gmls_pipe_ranks
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_mobility_ranks.sh $<TARGET_FILE:susp>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/cases/gmls_pipe_sphere.ini --set
                   gmls.points_per_side=8)
  set_tests_properties(cli.gmls_pipe_ranks PROPERTIES LABELS "mpi" PROCESSORS 2
                       ENVIRONMENT "${SUSP_TEST_ENV}")
  if(SUSP_WITH_MESH)
    add_test(NAME cli.gmls_mesh_body_ranks
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gmls_mobility_ranks.sh $<TARGET_FILE:susp>
                     ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/cases/gmls_mesh_body.ini --set
                     gmls.points_per_side=8)
    set_tests_properties(cli.gmls_mesh_body_ranks PROPERTIES LABELS "mpi" PROCESSORS 2
                         ENVIRONMENT "${SUSP_TEST_ENV}")
  endif()
endif()
