# Conformance suite: one ctest per row of the backend registry list (common/backend_registry.c,
# read by cmake/backends.cmake into SUSP_BACKEND_ROWS), on 1 and 2 ranks, label conformance.
# A row that is not built exits 77: reported as skipped.
option(SUSP_TEST_TOY_BACKEND "Add the test-only toy backend (tests/conformance/toy_backend.c) to the registry of the test build" ON)

set(_registry susp_registry)
if(SUSP_TEST_TOY_BACKEND)
  # The toy backend `toy` lives in susp_toy (the registry links susp_<name>).
  add_library(susp_toy STATIC toy_backend.c)
  target_compile_options(susp_toy PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(susp_toy PUBLIC susp_common)
  susp_add_registry(susp_registry_test DEFINITIONS SUSP_TEST_TOY_BACKEND=1)
  set(_registry susp_registry_test)
endif()

# Its own copy of the test support (susp_test_support links the production registry).
add_executable(test_conformance test_conformance.c ${CMAKE_CURRENT_SOURCE_DIR}/../support/susp_test.c)
target_include_directories(test_conformance PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_compile_options(test_conformance PRIVATE ${SUSP_WARNINGS})
target_link_libraries(test_conformance PRIVATE ${_registry} PkgConfig::CMOCKA PkgConfig::LAPACKE)

foreach(row ${SUSP_BACKEND_ROWS})
  string(REPLACE "." ";" _parts ${row})
  foreach(np 1 2)
    add_test(NAME conformance.${row}.np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:test_conformance> ${_parts})
    set_tests_properties(conformance.${row}.np${np} PROPERTIES LABELS "conformance" PROCESSORS ${np}
                         SKIP_RETURN_CODE 77 ENVIRONMENT "${SUSP_TEST_ENV}")
  endforeach()
endforeach()
