# GMLS backend. Sources are globbed; the library exists once it has sources.
file(GLOB SUSP_GMLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
if(SUSP_GMLS_SOURCES)
  add_library(susp_gmls STATIC ${SUSP_GMLS_SOURCES})
  target_include_directories(susp_gmls PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(susp_gmls PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(susp_gmls PUBLIC susp_common PRIVATE PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
  target_compile_definitions(susp_gmls PUBLIC SUSP_HAVE_GMLS=1)
endif()

# Benchmark program (scripts/bench_gmls runs it); not part of the library.
if(TARGET susp_gmls AND SUSP_BENCHMARKS)
  add_executable(bench_gmls ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_gmls.c)
  target_compile_options(bench_gmls PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_gmls PRIVATE susp_gmls)
endif()
