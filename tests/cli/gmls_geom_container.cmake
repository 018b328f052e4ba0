# GMLS containers from a shape (issue 13; gmls/stokes_domain_shape.c, docs/gmls_domains.md):
# gmls.container = constriction and mesh build their clouds; a vessel that does not fit the box,
# a mesh container that is open or leaves the box, and a particle outside the container exit 2
# naming the file, the line and the key.
if(TARGET susp_gmls)
  set(C ${CMAKE_CURRENT_SOURCE_DIR}/cases)
  set(_con ${CMAKE_SOURCE_DIR}/cases/gmls_constriction.ini)
  susp_cli_test(NAME gmls_geom_container_constriction_check EXIT 0
                PATTERN "gmls cloud +[0-9]+ points: [0-9]+ fluid .*, [0-9]+ wall, [0-9]+ on body 0"
                ARGS check ${_con} --set gmls.points_per_side=8)
  susp_cli_test(NAME gmls_geom_container_constriction_length EXIT 2
                PATTERN "key 'gmls.constriction_length': .*must fit the domain's z length"
                ARGS check ${_con} --set gmls.constriction_length=1.5)
  susp_cli_test(NAME gmls_geom_container_constriction_radius EXIT 2
                PATTERN "key 'gmls.container_radius': .*does not fit the domain's cross-section"
                ARGS check ${_con} --set gmls.container_radius=0.6)
  susp_cli_test(NAME gmls_geom_container_flow EXIT 2
                PATTERN "key 'flow.kind': .*constriction has its wall at rest"
                ARGS check ${_con} --set flow.kind=linear)
  susp_cli_test(NAME gmls_geom_container_walls EXIT 2
                PATTERN "key 'gmls.walls': .*constriction replaces the box's walls"
                ARGS check ${_con} --set gmls.walls=all)
  susp_cli_test(NAME gmls_geom_container_body_outside EXIT 2
                PATTERN "gmls_geom_container_outside.ini:11: key 'particles.file': particle 0 .*is not inside the gmls.container = constriction"
                ARGS check ${C}/gmls_geom_container_outside.ini)
  susp_cli_test(NAME gmls_geom_container_mesh_unset EXIT 2
                PATTERN "key 'gmls.container': gmls.container = mesh needs gmls.container_mesh"
                ARGS check ${_con} --set gmls.container=mesh)
  if(SUSP_WITH_MESH)
    susp_cli_test(NAME gmls_geom_container_mesh_check EXIT 0
                  PATTERN "gmls cloud +[0-9]+ points: [0-9]+ fluid .*, [0-9]+ wall, [0-9]+ on body 0"
                  ARGS check ${C}/gmls_geom_container_mesh.ini)
    susp_cli_test(NAME gmls_geom_container_mesh_open EXIT 2
                  PATTERN "gmls_geom_container_mesh_open.ini:13: key 'gmls.container_mesh': .*not closed"
                  ARGS check ${C}/gmls_geom_container_mesh_open.ini)
    susp_cli_test(NAME gmls_geom_container_mesh_scale EXIT 2
                  PATTERN "key 'gmls.container_mesh_scale': .*leaves the box"
                  ARGS check ${C}/gmls_geom_container_mesh.ini --set gmls.container_mesh_scale=0.6)
  endif()
endif()
