# Trilinos bridge tests (built only with the GMLS Stokes solver, i.e. Trilinos found). Each
# tests/trilinos/test_*.c is one cmocka executable run on 1 and 2 ranks, labelled unit and mpi;
# the names contain "trilinos".
file(GLOB tri_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${tri_srcs})
  get_filename_component(name ${src} NAME_WE)
  susp_add_test_exe(${name} ${src})
  foreach(np 1 2)
    add_test(NAME unit.${name}.np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(unit.${name}.np${np} PROPERTIES LABELS "unit;mpi" PROCESSORS ${np}
                         ENVIRONMENT "${SUSP_TEST_ENV}")
  endforeach()
endforeach()

# Timing program for docs/gmls_solvers.md (not a test).
add_executable(bench_trilinos_poisson ${CMAKE_CURRENT_SOURCE_DIR}/bench_trilinos_poisson.c)
target_compile_options(bench_trilinos_poisson PRIVATE ${SUSP_WARNINGS})
target_link_libraries(bench_trilinos_poisson PRIVATE susp_all)
