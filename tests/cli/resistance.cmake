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
