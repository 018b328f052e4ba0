# FCM backend: shared kernels in fcm/ (envelope widths, FFT plans, dipole tensor, stresslet
# PCG), the periodic box solver in periodic/, the channel solver in channel/, the two-sphere
# resistance functions in lubrication/. Public headers: include/ (fcm.h, fcm_periodic.h,
# channel.h, resistance.h). Each folder is an object library whose own folder (and, for the
# solvers, fcm/ with kernels_impl.h) is a PRIVATE include directory, so a *_impl.h included
# from elsewhere fails to build. Sources are globbed: a new .c in a folder needs no edit here.
set(SUSP_FCM_PARTS kernels periodic channel lubrication)
set(SUSP_FCM_DIR_kernels .)
set(SUSP_FCM_DIR_periodic periodic)
set(SUSP_FCM_DIR_channel channel)
set(SUSP_FCM_DIR_lubrication lubrication)
set(SUSP_FCM_OBJECTS)
foreach(part ${SUSP_FCM_PARTS})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${SUSP_FCM_DIR_${part}})
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.c)
  add_library(susp_fcm_${part} OBJECT ${srcs})
  target_include_directories(susp_fcm_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${dir})
  target_include_directories(susp_fcm_${part} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(susp_fcm_${part} SYSTEM PRIVATE ${FFTW3_MPI_INCLUDE})
  target_compile_options(susp_fcm_${part} PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(susp_fcm_${part} PUBLIC susp_common PRIVATE PkgConfig::FFTW3)
  list(APPEND SUSP_FCM_OBJECTS $<TARGET_OBJECTS:susp_fcm_${part}>)
endforeach()
# The resistance matrices solve small dense systems (LAPACKE_dsyev, dgesv); the lubrication
# preconditioner is a sparse Cholesky (SuiteSparse CHOLMOD, Debian libsuitesparse-dev).
target_link_libraries(susp_fcm_lubrication PRIVATE PkgConfig::LAPACKE)
find_path(SUSP_CHOLMOD_INCLUDE suitesparse/cholmod.h REQUIRED)
find_library(SUSP_CHOLMOD_LIB cholmod REQUIRED)
target_include_directories(susp_fcm_lubrication SYSTEM PRIVATE ${SUSP_CHOLMOD_INCLUDE})

add_library(susp_fcm STATIC ${SUSP_FCM_OBJECTS})
target_include_directories(susp_fcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(susp_fcm PUBLIC susp_common
                      PRIVATE PkgConfig::FFTW3 ${FFTW3_MPI_LIB} PkgConfig::LAPACKE ${LAPACK_LIBRARIES}
                      ${SUSP_CHOLMOD_LIB})
target_compile_definitions(susp_fcm PUBLIC SUSP_HAVE_FCM=1)

# Benchmarks (not tests): scripts/bench_fcm_periodic and scripts/bench_resistance run them.
if(SUSP_BENCHMARKS)
  add_executable(bench_fcm_periodic periodic/bench/bench_fcm_periodic.c)
  target_compile_options(bench_fcm_periodic PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_fcm_periodic PRIVATE susp_fcm)
  add_executable(bench_resistance lubrication/bench/bench_resistance.c)
  target_compile_options(bench_resistance PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(bench_resistance PRIVATE susp_fcm)
  # scripts/accuracy_fcm_lubrication.py and scripts/bench_fcm_periodic run it
  add_executable(study_lubrication lubrication/bench/study_lubrication.c)
  target_compile_options(study_lubrication PRIVATE ${SUSP_WARNINGS})
  target_link_libraries(study_lubrication PRIVATE susp_fcm PkgConfig::LAPACKE)
endif()
