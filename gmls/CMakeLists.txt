# GMLS backend. Sources are globbed; the library exists once it has sources.
file(GLOB SUSP_GMLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
if(SUSP_GMLS_SOURCES)
  add_library(susp_gmls STATIC ${SUSP_GMLS_SOURCES})
  target_include_directories(susp_gmls PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(susp_gmls PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(susp_gmls PUBLIC susp_common PRIVATE PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
  target_compile_definitions(susp_gmls PUBLIC SUSP_HAVE_GMLS=1)
  # SuiteSparse UMFPACK: the serial direct reference solver of the Stokes system
  # (Debian libsuitesparse-dev, scripts/setup-deps.sh).
  find_path(SUSP_UMFPACK_INCLUDE suitesparse/umfpack.h REQUIRED)
  find_library(SUSP_UMFPACK_LIB umfpack REQUIRED)
  target_include_directories(susp_gmls PRIVATE ${SUSP_UMFPACK_INCLUDE})
  target_link_libraries(susp_gmls PUBLIC ${SUSP_UMFPACK_LIB})
  # the GMLS Stokes backend (gmls/stokes*.c; registry row `gmls`): direct solves need only
  # UMFPACK, gmls.stokes_solver = iterative needs the Trilinos bridge below
  target_compile_definitions(susp_gmls PUBLIC SUSP_HAVE_GMLS_STOKES=1)
endif()

# The Trilinos bridge: the one C++ translation unit (C API in trilinos_bridge.h). Trilinos'
# imported targets carry no include directories, so they are added here, as SYSTEM includes
# (their headers' warnings are not ours and would break -Werror).
if(TARGET susp_gmls AND SUSP_GMLS_STOKES)
  add_library(susp_trilinos_bridge STATIC ${CMAKE_CURRENT_SOURCE_DIR}/trilinos_bridge.cpp)
  target_compile_features(susp_trilinos_bridge PRIVATE cxx_std_17)
  target_include_directories(susp_trilinos_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(susp_trilinos_bridge SYSTEM PRIVATE ${Trilinos_INCLUDE_DIRS}
                             ${Trilinos_TPL_INCLUDE_DIRS})
  # -Wshadow and -Wpedantic are kept; -Wstrict-prototypes / -Wvla are C-only flags.
  target_compile_options(susp_trilinos_bridge PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         $<$<BOOL:${SUSP_WERROR}>:-Werror>)
  # OpenMPI's deprecated C++ bindings are not wanted (MPI is used through its C API).
  target_compile_definitions(susp_trilinos_bridge PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(susp_trilinos_bridge PUBLIC susp_common PRIVATE ${Trilinos_LIBRARIES}
                        ${Trilinos_TPL_LIBRARIES})
  target_link_libraries(susp_gmls PUBLIC susp_trilinos_bridge)
  target_compile_definitions(susp_gmls PUBLIC SUSP_HAVE_TRILINOS=1)
  target_compile_definitions(susp_trilinos_bridge PUBLIC SUSP_HAVE_TRILINOS=1)
elseif(TARGET susp_gmls)
  message(STATUS "GMLS: Stokes with the direct (UMFPACK) solver only; no Trilinos bridge (see above)")
endif()

# Benchmark program (scripts/bench_gmls runs it); not part of the library.
if(TARGET susp_gmls AND SUSP_BENCHMARKS)
  add_executable(bench_gmls ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_gmls.c)
  target_compile_options(bench_gmls PRIVATE ${SUSP_WARNINGS})
  # LAPACKE: the bare QR of the local problems, timed beside the stencils
  target_link_libraries(bench_gmls PRIVATE susp_gmls PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
endif()

# The Stokes benchmark (scripts/bench_gmls_stokes runs it): phase times, iterations, peak RSS and
# one matrix-vector product of the assembled operator, as JSON.
if(TARGET susp_gmls AND SUSP_BENCHMARKS)
  add_executable(bench_gmls_stokes ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_gmls_stokes.c)
  target_compile_options(bench_gmls_stokes PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_gmls_stokes PRIVATE susp_gmls)
endif()

# The moving-body benchmark (scripts/bench_gmls_moving runs it): a step's phases, local against
# full rebuild, as JSON.
if(TARGET susp_gmls AND SUSP_BENCHMARKS)
  add_executable(bench_gmls_moving ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_gmls_moving.c)
  target_compile_options(bench_gmls_moving PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_gmls_moving PRIVATE susp_gmls)
endif()

# The Krylov solver study on assembled GMLS Stokes systems (docs/gmls_solvers.md, "The enriched
# systems"): each configuration against the direct solve, as JSON lines.
if(TARGET susp_gmls AND TARGET susp_trilinos_bridge AND SUSP_BENCHMARKS)
  add_executable(bench_gmls_solver_study ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_gmls_solver_study.c)
  target_compile_options(bench_gmls_solver_study PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_gmls_solver_study PRIVATE susp_gmls)
endif()
