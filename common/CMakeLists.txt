# The shared layer. Sources are globbed so that modules can be added without editing here.
file(GLOB SUSP_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# The backend registry is not part of susp_common: it names the backends, so it is compiled
# into susp_registry, linked after them (cmake/backends.cmake).
list(FILTER SUSP_COMMON_SOURCES EXCLUDE REGEX "/backend_registry\\.c$")
add_library(susp_common STATIC ${SUSP_COMMON_SOURCES})
target_include_directories(susp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${CMAKE_BINARY_DIR}/generated)
target_compile_options(susp_common PRIVATE ${SUSP_WARNINGS})
target_compile_definitions(susp_common PUBLIC _XOPEN_SOURCE=700)
target_include_directories(susp_common SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(susp_common PUBLIC MPI::MPI_C ${HDF5_C_LIBRARIES} PkgConfig::INIH
                                         PkgConfig::JANSSON m)
if(SUSP_OPENMP)
  target_link_libraries(susp_common PUBLIC OpenMP::OpenMP_C)
endif()

# The mesh bridge (mesh_bridge.cpp, C API mesh.h): the shared layer's one C++ translation unit,
# an object library folded into susp_common (CGAL's flags stay on this file; the C sources keep
# theirs). -Wstrict-prototypes / -Wvla are C-only flags.
if(SUSP_WITH_MESH)
  add_library(susp_mesh_bridge OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/mesh_bridge.cpp)
  target_compile_features(susp_mesh_bridge PRIVATE cxx_std_17)
  target_include_directories(susp_mesh_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                      ${CMAKE_BINARY_DIR}/generated)
  target_compile_options(susp_mesh_bridge PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         $<$<BOOL:${SUSP_WERROR}>:-Werror>)
  # OpenMPI's deprecated C++ bindings are not wanted (context.h includes mpi.h for the C API).
  target_compile_definitions(susp_mesh_bridge PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(susp_mesh_bridge PRIVATE MPI::MPI_C assimp::assimp CGAL::CGAL)
  target_link_libraries(susp_common PRIVATE susp_mesh_bridge)
  target_compile_definitions(susp_common PUBLIC SUSP_HAVE_MESH=1)
endif()
