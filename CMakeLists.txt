cmake_minimum_required(VERSION 3.25)
project(susp VERSION 0.1.0 LANGUAGES C)

# ---- options ---------------------------------------------------------------
option(SUSP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SUSP_WERROR "Treat warnings as errors (CI sets this)" OFF)
option(SUSP_OPENMP "Use OpenMP for thread-parallel loops" ON)
option(SUSP_WITH_GMLS "Build the GMLS backend" ON)
option(SUSP_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang; scripts/fuzz.sh)" OFF)
option(SUSP_WITH_TRILINOS "GMLS Stokes solver through Trilinos (Tpetra, Belos, Ifpack2, MueLu, Teko)" ON)
option(SUSP_BENCHMARKS "Build the benchmark programs (fcm/, gmls/ bench/; CI builds them)" ON)
include(GNUInstallDirs)
include(CTest) # BUILD_TESTING (default ON): the tests and cmocka; OFF needs no cmocka

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(SUSP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wvla -Wstrict-prototypes)
if(SUSP_WERROR)
  list(APPEND SUSP_WARNINGS -Werror)
endif()
if(SUSP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SUSP_FUZZ) # coverage for libFuzzer in every library, ASan + UBSan (UB aborts)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SUSP_FUZZ needs clang (configure with CC=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian packages; scripts/setup-deps.sh installs them) -----
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_MPI_LIB fftw3_mpi REQUIRED)
find_path(FFTW3_MPI_INCLUDE fftw3-mpi.h REQUIRED)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "susp needs the parallel (OpenMPI) HDF5 build: apt-get install libhdf5-openmpi-dev")
endif()
# LAPACKE (and the LAPACK under it) is linked only by the modules that call it: the GMLS
# stencils and the FCM resistance matrices.
set(BLA_VENDOR OpenBLAS)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_package(LAPACK REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
if(BUILD_TESTING)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
endif()
if(SUSP_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS C)
endif()
find_program(SUSP_PYTHON /usr/bin/python3)

# Trilinos (the GMLS Stokes solver): C++ only for the bridge gmls/trilinos_bridge.cpp. C++17
# without GNU extensions (Debian's KokkosConfig complains otherwise); found as a CONFIG package
# and optional: without it FCM and the GMLS operator core still build.
set(SUSP_GMLS_STOKES OFF)
set(SUSP_NO_TRILINOS_HINT "the GMLS Stokes solver needs Trilinos 13.2: run scripts/setup-deps.sh \
(apt-get install libtrilinos-{tpetra,belos,ifpack2,muelu,teko,...}-dev libscotch-dev \
libptscotch-dev, see docs/gmls_solvers.md) and reconfigure with -DSUSP_WITH_TRILINOS=ON")
if(SUSP_WITH_GMLS AND SUSP_WITH_TRILINOS)
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(Trilinos CONFIG COMPONENTS Tpetra Belos OPTIONAL_COMPONENTS Ifpack2 MueLu Teko)
  set(_missing)
  foreach(pkg Ifpack2 MueLu Teko)
    if(NOT Trilinos_${pkg}_FOUND)
      list(APPEND _missing ${pkg})
    endif()
  endforeach()
  if(Trilinos_FOUND AND NOT _missing)
    set(SUSP_GMLS_STOKES ON)
    message(STATUS "Trilinos ${Trilinos_VERSION} found: GMLS Stokes solver on")
  elseif(Trilinos_FOUND)
    message(WARNING "Trilinos ${Trilinos_VERSION} lacks ${_missing}: building FCM and the GMLS operator core only; ${SUSP_NO_TRILINOS_HINT}")
  else()
    message(WARNING "Trilinos not found: building FCM and the GMLS operator core only; ${SUSP_NO_TRILINOS_HINT}")
  endif()
elseif(SUSP_WITH_GMLS)
  message(STATUS "SUSP_WITH_TRILINOS=OFF: GMLS Stokes solver off; ${SUSP_NO_TRILINOS_HINT}")
endif()

# Triangle-mesh bodies (common/mesh_bridge.cpp, C API common/mesh.h): assimp reads STL/OBJ/PLY,
# CGAL (header-only; Boost, GMP, MPFR under it) gives the AABB-tree distance and inside queries.
# Optional: without them everything else builds, and asking for a mesh body is an input error that
# says how to enable it. Default ON when both are found.
if(NOT DEFINED SUSP_WITH_MESH OR SUSP_WITH_MESH)
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(assimp CONFIG QUIET)
  set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
  find_package(CGAL CONFIG QUIET)
endif()
set(_susp_mesh_found OFF)
if(assimp_FOUND AND CGAL_FOUND)
  set(_susp_mesh_found ON)
endif()
option(SUSP_WITH_MESH "Triangle-mesh bodies: assimp + CGAL (libassimp-dev libcgal-dev)" ${_susp_mesh_found})
set(SUSP_NO_MESH_HINT "mesh bodies need assimp and CGAL: run scripts/setup-deps.sh (apt-get install \
libassimp-dev libcgal-dev) and reconfigure with -DSUSP_WITH_MESH=ON")
if(SUSP_WITH_MESH AND NOT _susp_mesh_found)
  message(FATAL_ERROR "SUSP_WITH_MESH=ON but assimp or CGAL was not found; ${SUSP_NO_MESH_HINT}")
elseif(SUSP_WITH_MESH)
  message(STATUS "assimp ${assimp_VERSION} and CGAL ${CGAL_VERSION} found: mesh bodies on")
else()
  message(STATUS "mesh bodies off; ${SUSP_NO_MESH_HINT}")
endif()

# ---- version information baked into the binary -----------------------------
# The git hash is read when the binary is built (target susp_version, cmake/susp_version.cmake),
# so a commit after configuring still shows in `susp version` and run.h5.
find_program(SUSP_GIT git)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(SUSP_BUILD_FLAGS "${CMAKE_BUILD_TYPE} ${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${_bt}} sanitize=${SUSP_SANITIZE} openmp=${SUSP_OPENMP}")
add_custom_target(susp_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/susp_version.h -DVERSION=${PROJECT_VERSION}
          "-DFLAGS=${SUSP_BUILD_FLAGS}" -DGIT=${SUSP_GIT} -P ${CMAKE_SOURCE_DIR}/cmake/susp_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/susp_version.h
  COMMENT "susp_version.h (git hash of HEAD)" VERBATIM)

# ---- the project ------------------------------------------------------------
add_subdirectory(common)
add_subdirectory(fcm)
if(SUSP_WITH_GMLS)
  add_subdirectory(gmls)
endif()
# The backend registry (common/backend_registry.c, linked after the backends) and the list's
# CMake side: cmake/backends.cmake.
include(cmake/backends.cmake)
# Everything a program or test may link: the shared layer, the registry and the built backends.
add_library(susp_all INTERFACE)
target_link_libraries(susp_all INTERFACE susp_registry)
add_subdirectory(app)
add_dependencies(susp susp_version)

# ---- install: `cmake --install build --prefix P` gives P/bin/susp ---------------------
install(TARGETS susp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/susp/cases)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
