# Checkpoints validated as input (issue 10 item 9): exit 2, a clear message, nothing re-saved.
set(C ${CMAKE_CURRENT_SOURCE_DIR}/cases)
foreach(mode nan_pos outside_wall overlap nan_dt other_case past_end)
  add_test(NAME cli.restart_refuses_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_validation.sh $<TARGET_FILE:susp>
                   ${C}/contacts.ini ${mode})
  set_tests_properties(cli.restart_refuses_${mode} PROPERTIES LABELS "unit" ENVIRONMENT "${SUSP_TEST_ENV}")
endforeach()
