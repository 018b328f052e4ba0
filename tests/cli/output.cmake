# meshio (python3-meshio) and h5py read the run.xdmf/run.h5 that tests/unit/test_output writes.
if(SUSP_PYTHON)
  set(_run ${CMAKE_CURRENT_BINARY_DIR}/output_meshio_run)
  add_test(NAME cli.output_meshio
           COMMAND bash -c "rm -rf '${_run}' && mkdir -p '${_run}' && SUSP_TEST_KEEP_OUTPUT='${_run}' '$<TARGET_FILE:test_output>' >/dev/null && '${SUSP_PYTHON}' '${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_xdmf.py' '${_run}'")
  set_tests_properties(cli.output_meshio PROPERTIES LABELS unit ENVIRONMENT "${SUSP_TEST_ENV}")
endif()

# Issue 10 item 6: run.h5 survives SIGKILL at random moments (5 kills, seeded) with every frame
# the progress log proves was written intact and equal to an uninterrupted run's.
if(SUSP_PYTHON)
  add_test(NAME cli.kill_output
           COMMAND ${SUSP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/kill_output.py
                   $<TARGET_FILE:susp> ${CMAKE_CURRENT_SOURCE_DIR}/cases/kill_output.ini
                   ${CMAKE_CURRENT_BINARY_DIR}/kill_output 5 11)
  set_tests_properties(cli.kill_output PROPERTIES LABELS unit ENVIRONMENT "${SUSP_TEST_ENV}")
endif()
