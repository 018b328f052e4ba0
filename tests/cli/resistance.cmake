# susp resistance: JSON with exact, FCM and correction objects and Z^M values (issue 6).
susp_cli_test(NAME resistance_json EXIT 0 PATTERN "\"correction\": \\{"
              ARGS resistance --lambda 0.5 --gap 0.1 --terms 100)
susp_cli_test(NAME resistance_far EXIT 0 PATTERN "\"far\": \\{"
              ARGS resistance --lambda 0.5 --gap 0.1 --terms 50)
susp_cli_test(NAME resistance_zm EXIT 0 PATTERN "\"Z12M\": -0\\.0[0-9]+"
              ARGS resistance --lambda 0.5 --gap 0.1 --terms 100)
susp_cli_test(NAME resistance_bad_lambda EXIT 2 PATTERN "--lambda -1 is outside the validated range \\[0.25, 4\\]"
              ARGS resistance --lambda -1 --gap 0.1)
# A list of gaps in one run (what scripts/plot_resistance.py uses), and a bad list.
susp_cli_test(NAME resistance_gaps EXIT 0 PATTERN "\"points\": "
              ARGS resistance --lambda 0.5 --gaps 0.01,0.1,1 --terms 50)
susp_cli_test(NAME resistance_bad_gaps EXIT 2 PATTERN "--gaps must be a comma-separated list"
              ARGS resistance --lambda 0.5 --gaps 0.1,-1)
# Issue 10, item 13: exactly the validated range lambda in [0.25, 4] (lambda > 1 by the 1 <-> 2
# symmetry, docs/resistance.md), integral --terms, finite numbers, and --help.
foreach(l 0.1 0.2 0.2499 4.0001 5 10)
  susp_cli_test(NAME err_resistance_lambda_${l} EXIT 2
                PATTERN "--lambda ${l} is outside the validated range \\[0.25, 4\\]"
                ARGS resistance --lambda ${l} --gap 0.1 --terms 20)
endforeach()
susp_cli_test(NAME resistance_lambda_min EXIT 0 PATTERN "\"lambda\": 0.25," ARGS resistance --lambda 0.25 --gap 0.1 --terms 20)
susp_cli_test(NAME resistance_lambda_max EXIT 0 PATTERN "\"lambda\": 4.0," ARGS resistance --lambda 4 --gap 0.1 --terms 20)
susp_cli_test(NAME err_resistance_lambda_nan EXIT 2 PATTERN "bad number 'nan' for --lambda \\(a finite number is needed\\)" ARGS resistance --lambda nan --gap 0.1)
susp_cli_test(NAME err_resistance_gap_inf EXIT 2 PATTERN "bad number 'inf' for --gap" ARGS resistance --lambda 0.5 --gap inf)
susp_cli_test(NAME err_resistance_terms_fraction EXIT 2 PATTERN "--terms 50.5: expected a whole number in \\[12, 600\\]" ARGS resistance --lambda 0.5 --gap 0.1 --terms 50.5)
susp_cli_test(NAME err_resistance_terms_huge EXIT 2 PATTERN "--terms 1e30: expected a whole number in \\[12, 600\\]" ARGS resistance --lambda 0.5 --gap 0.1 --terms 1e30)
susp_cli_test(NAME resistance_help EXIT 0 PATTERN "--lambda L +size ratio a2/a1 in \\[0.25, 4\\]" ARGS resistance --help)
susp_cli_test(NAME resistance_help_anywhere EXIT 0 PATTERN "usage: susp resistance" ARGS resistance --lambda 0.5 --help)
# lambda > 1 is lambda < 1 with the spheres exchanged: every printed value at lambda = 4 equals
# the 11 <-> 22, 12 <-> 21 member at lambda = 1/4 (docs/resistance.md "Conventions").
add_test(NAME cli.resistance_symmetry
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resistance_symmetry.sh $<TARGET_FILE:susp>)
set_tests_properties(cli.resistance_symmetry PROPERTIES LABELS unit ENVIRONMENT "${SUSP_TEST_ENV}")
