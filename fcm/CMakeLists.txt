# FCM backend. Sources are globbed; the library exists once it has sources.
file(GLOB SUSP_FCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/lubrication/*.c)
if(SUSP_FCM_SOURCES)
  add_library(susp_fcm STATIC ${SUSP_FCM_SOURCES})
  target_include_directories(susp_fcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CMAKE_CURRENT_SOURCE_DIR}/lubrication)
  target_compile_options(susp_fcm PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(susp_fcm PUBLIC susp_common PkgConfig::FFTW3 ${FFTW3_MPI_LIB})
  target_include_directories(susp_fcm SYSTEM PUBLIC ${FFTW3_MPI_INCLUDE})
  target_compile_definitions(susp_fcm PUBLIC SUSP_HAVE_FCM=1)
endif()

# Benchmark (not a test): scripts/bench_fcm_periodic runs it.
if(SUSP_FCM_SOURCES)
  add_executable(bench_fcm_periodic bench/bench_fcm_periodic.c)
  target_compile_options(bench_fcm_periodic PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_fcm_periodic PRIVATE susp_fcm)
endif()

# Benchmark of the resistance module (not a test): scripts/bench_resistance runs it.
if(SUSP_FCM_SOURCES)
  add_executable(bench_resistance bench/bench_resistance.c)
  target_compile_options(bench_resistance PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_resistance PRIVATE susp_fcm)
endif()
