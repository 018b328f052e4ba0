# Tests: each tests/<label>/test_*.c is one cmocka executable and one ctest test labelled by its
# folder. tests/mpi/test_*.c also run on 2 ranks (label mpi). tests/slow/ is left out of the
# default run (scripts/run-tests.sh runs ctest -LE slow).
set(SUSP_TEST_ENV
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    "OMPI_MCA_mpi_yield_when_idle=1;OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1"
    "OMPI_MCA_btl=self,vader;OMPI_MCA_btl_vader_single_copy_mechanism=none"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan.supp:fast_unwind_on_malloc=0"
    "ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_stack_use_after_return=0"
    "SUSP_SOURCE_DIR=${CMAKE_SOURCE_DIR};SUSP_BINARY=$<TARGET_FILE:susp>")

add_library(susp_test_support STATIC support/susp_test.c)
target_include_directories(susp_test_support PUBLIC support)
target_link_libraries(susp_test_support PUBLIC susp_all PkgConfig::CMOCKA)

function(susp_add_test_exe name src)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(${name} PRIVATE susp_test_support)
endfunction()

foreach(label unit validation stability slow)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/test_*.c)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    susp_add_test_exe(${name} ${src})
    add_test(NAME ${label}.${name} COMMAND ${name})
    set(labels ${label})
    if(label STREQUAL "slow")
      set(labels "slow;validation")
    endif()
    set_tests_properties(${label}.${name} PROPERTIES LABELS "${labels}" ENVIRONMENT "${SUSP_TEST_ENV}")
  endforeach()
endforeach()

# Five periods of three spheres near contact, each ~3-9 min wall on the shared machine (the
# step controller's sub-steps; docs/lubrication_seed_studies.md §2.2.2): past ctest's 1500 s.
if(TEST slow.test_lubric_seed_three_spheres)
  set_tests_properties(slow.test_lubric_seed_three_spheres PROPERTIES TIMEOUT 3600)
endif()

# The FCM resistance study and the GMLS two-sphere tests (tests/support/gmls_geom_pair.h: the exact
# pair mobility) call LAPACKE themselves (the libraries link it privately).
foreach(t test_resistance_fcm_periodic test_gmls_geom_two_spheres test_gmls_geom_two_spheres_long)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
  endif()
endforeach()

file(GLOB mpi_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.c)
foreach(src ${mpi_srcs})
  get_filename_component(name ${src} NAME_WE)
  susp_add_test_exe(${name} ${src})
  foreach(np 1 2)
    add_test(NAME mpi.${name}.np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(mpi.${name}.np${np} PROPERTIES LABELS "mpi" PROCESSORS ${np}
                         ENVIRONMENT "${SUSP_TEST_ENV}")
  endforeach()
endforeach()

add_subdirectory(cli)
add_subdirectory(stability)
add_subdirectory(conformance)
add_subdirectory(fuzz)
if(TARGET susp_trilinos_bridge)
  add_subdirectory(trilinos)
endif()
