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
