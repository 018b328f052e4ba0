# Every case file shipped in cases/ is valid (susp check exits 0).
file(GLOB shipped_cases CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.ini)
foreach(case_file ${shipped_cases})
  get_filename_component(case_name ${case_file} NAME_WE)
  susp_cli_test(NAME case_${case_name} EXIT 0 PATTERN "valid" ARGS check ${case_file})
endforeach()
