# FCM backend: shared kernels in fcm/, the periodic box solver in periodic/, the channel solver
# in channel/, the two-sphere resistance functions in lubrication/.
file(GLOB SUSP_FCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/periodic/*.c ${CMAKE_CURRENT_SOURCE_DIR}/channel/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/lubrication/*.c)
add_library(susp_fcm STATIC ${SUSP_FCM_SOURCES})
target_include_directories(susp_fcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/periodic
                           ${CMAKE_CURRENT_SOURCE_DIR}/channel ${CMAKE_CURRENT_SOURCE_DIR}/lubrication)
target_compile_options(susp_fcm PRIVATE ${SUSP_WARNINGS})
target_link_libraries(susp_fcm PUBLIC susp_common PkgConfig::FFTW3 ${FFTW3_MPI_LIB})
target_include_directories(susp_fcm SYSTEM PUBLIC ${FFTW3_MPI_INCLUDE})
target_compile_definitions(susp_fcm PUBLIC SUSP_HAVE_FCM=1)

# Benchmarks (not tests): scripts/bench_fcm_periodic and scripts/bench_resistance run them.
add_executable(bench_fcm_periodic periodic/bench/bench_fcm_periodic.c)
target_compile_options(bench_fcm_periodic PRIVATE ${SUSP_WARNINGS})
target_link_libraries(bench_fcm_periodic PRIVATE susp_fcm)
add_executable(bench_resistance lubrication/bench/bench_resistance.c)
target_compile_options(bench_resistance PRIVATE ${SUSP_WARNINGS})
target_link_libraries(bench_resistance PRIVATE susp_fcm)
