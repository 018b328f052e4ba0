# The CMake side of the backend registry. The list itself is SUSP_BACKEND_LIST in
# common/backend_registry.c (the only place that names backends); this file reads its rows
# instead of repeating them:
#   SUSP_BACKEND_ROWS   "name.variant" of every row (self.any;fcm.periodic;fcm.channel;...),
#                       used by tests/conformance to add one ctest per row;
#   susp_add_registry() compiles the list into a registry library that links, after itself,
#                       every backend library that exists. A backend `name` lives in the
#                       library target susp_<name> (self lives in susp_common).
set(SUSP_REGISTRY_SOURCE ${CMAKE_SOURCE_DIR}/common/backend_registry.c)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SUSP_REGISTRY_SOURCE})
file(READ ${SUSP_REGISTRY_SOURCE} _susp_text)
string(REGEX MATCHALL "\n  X\\(\"[a-z0-9_]+\", \"[a-z0-9_]+\"" _susp_rows "${_susp_text}")
set(SUSP_BACKEND_ROWS "")
set(SUSP_BACKEND_NAMES "")
foreach(_row ${_susp_rows})
  string(REGEX MATCH "X\\(\"([a-z0-9_]+)\", \"([a-z0-9_]+)\"" _m "${_row}")
  list(APPEND SUSP_BACKEND_ROWS "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
  list(APPEND SUSP_BACKEND_NAMES "${CMAKE_MATCH_1}")
endforeach()
list(REMOVE_DUPLICATES SUSP_BACKEND_NAMES)
message(STATUS "susp backend registry rows: ${SUSP_BACKEND_ROWS}")

# susp_add_registry(<target> [DEFINITIONS defs...]): the registry compiled with the given
# compile definitions (the test build adds SUSP_TEST_TOY_BACKEND=1), linked to the libraries
# of the backends of the list that exist at this point.
function(susp_add_registry target)
  cmake_parse_arguments(ARG "" "" "DEFINITIONS" ${ARGN})
  add_library(${target} STATIC ${SUSP_REGISTRY_SOURCE})
  target_compile_options(${target} PRIVATE ${SUSP_WARNINGS})
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  set(_built "")
  foreach(_name ${SUSP_BACKEND_NAMES})
    if(TARGET susp_${_name})
      target_link_libraries(${target} PUBLIC susp_${_name})
      list(APPEND _built ${_name})
    endif()
  endforeach()
  target_link_libraries(${target} PUBLIC susp_common)
  message(STATUS "${target}: backend libraries linked: ${_built}")
endfunction()

susp_add_registry(susp_registry)
