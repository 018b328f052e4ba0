# Every case file shipped in cases/ is valid (susp check exits 0).
file(GLOB shipped_cases CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.ini)
foreach(case_file ${shipped_cases})
  get_filename_component(case_name ${case_file} NAME_WE)
  susp_cli_test(NAME case_${case_name} EXIT 0 PATTERN "valid" ARGS check ${case_file})
endforeach()

# The seed-chapter cases of issue 12 (FCM with lubrication) also run to the end (exit 0); a few
# minutes each on the shared machine, so label slow.
foreach(case_name ch2_shear_collision ch4_cloud_oscillating_couette ch6_bidisperse_channel)
  add_test(NAME cli.case_run_lubric_${case_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh 0 "results in"
                   $<TARGET_FILE:susp> run ${CMAKE_SOURCE_DIR}/cases/${case_name}.ini
                   --out ${CMAKE_CURRENT_BINARY_DIR}/case_run_${case_name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(cli.case_run_lubric_${case_name} PROPERTIES LABELS "slow;validation"
                       ENVIRONMENT "${SUSP_TEST_ENV}")
endforeach()
