# Writes the version header at build time (the susp_version target runs this on every build):
# the git hash is that of HEAD when the binary is built, not when CMake was configured.
# configure_file rewrites the header only when its text changes, so an unchanged HEAD
# rebuilds nothing. Inputs (-D): SRC (source dir), OUT (header path), VERSION, FLAGS, GIT.
execute_process(COMMAND ${GIT} rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE SUSP_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT SUSP_GIT_HASH)
  set(SUSP_GIT_HASH "unknown")
endif()
set(PROJECT_VERSION "${VERSION}")
set(SUSP_BUILD_FLAGS "${FLAGS}")
configure_file(${SRC}/cmake/susp_version.h.in ${OUT} @ONLY)
