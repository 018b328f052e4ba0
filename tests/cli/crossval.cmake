# susp compare: cross-validation of backends (issue 14, docs/cross_validation.md). Test names
# contain `crossval`. The scripts assert computed values (tests/cli/scripts/test_crossval_*.py).
set(_cc ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(_cs ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
set(_co ${CMAKE_CURRENT_BINARY_DIR}/crossval)
function(susp_crossval_script name label script)
  add_test(NAME cli.${name} COMMAND /usr/bin/python3 ${_cs}/${script} $<TARGET_FILE:susp> ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "${label}" ENVIRONMENT "${SUSP_TEST_ENV}")
endfunction()
# --backends fcm,fcm at two settings: velocities equal `susp mobility`'s, differences, worst, RMS
# and gaps recomputed, keys finite
susp_crossval_script(crossval_fcm_fcm unit test_crossval_compare.py ${_cc}/crossval_three.ini
                     ${_co}/fcm_fcm)
# a backend that cannot run the case is skipped with the reason; --refine's FCM reference
susp_crossval_script(crossval_skip unit test_crossval_skip.py ${_cc}/crossval_lubrication.ini
                     ${_cc}/single_sphere.ini ${_co}/skip)
# study 3 at xi = 0.1: FCM without / with lubrication against the exact two-sphere functions
susp_crossval_script(crossval_two_spheres_fcm_exact validation test_crossval_two_spheres.py
                     ${CMAKE_SOURCE_DIR}/cases/crossval_two_spheres.ini ${_co}/two_spheres)
# study 3 at xi = 0.5 with the enriched, refined m = 3 GMLS (GMRES + ILUT) in a periodic box of 8:
# against the exact squeeze mobility with the box's images read off FCM + lubrication there
if(TARGET susp_trilinos_bridge)
  susp_crossval_script(gmls_stokes_two_spheres_squeeze validation
                       test_gmls_stokes_two_spheres_squeeze.py ${_cc}/gmls_two_spheres_squeeze.ini
                       ${_co}/gmls_two_spheres_squeeze)
endif()
# --steps K: a short run per backend, displacements compared; a linear flow in a periodic box
# cannot be stepped (exit 2, naming time.steps)
susp_crossval_script(crossval_steps unit test_crossval_steps.py
                     ${CMAKE_SOURCE_DIR}/cases/crossval_two_spheres.ini ${_co}/steps)
susp_cli_test(NAME crossval_steps_linear_flow EXIT 2
              PATTERN "time.steps.*linear background flow in a periodic box"
              ARGS compare ${CMAKE_SOURCE_DIR}/cases/ch2_three_spheres_oscillating.ini
                   --backends fcm,fcm --steps 2 --out ${_co}/steps_linear)
susp_cli_test(NAME crossval_steps_bad EXIT 2 PATTERN "--steps 0: expected a whole number"
              ARGS compare ${_cc}/single_sphere.ini --steps 0)
if(TARGET susp_gmls)
  # the GMLS Hasimoto frame shifted into FCM's (N = 8: about 1 s)
  susp_crossval_script(crossval_gmls_frame unit test_crossval_gmls_frame.py
                       ${CMAKE_SOURCE_DIR}/cases/crossval_periodic_sphere.ini ${_co}/gmls_frame)
endif()
# bad input: exit 2 naming what is wrong (file/line/key for case keys)
susp_cli_test(NAME crossval_bad_backend EXIT 2 PATTERN "--backends: there is no backend 'fcmm' \\(built:"
              ARGS compare ${_cc}/single_sphere.ini --backends fcm,fcmm --out ${_co}/bad)
susp_cli_test(NAME crossval_bad_run_set EXIT 2
              PATTERN "--run-set 3:fcm.points_per_radius=4: K must be between 1 and 2"
              ARGS compare ${_cc}/single_sphere.ini --backends fcm,fcm --run-set 3:fcm.points_per_radius=4)
susp_cli_test(NAME crossval_bad_run_set_key EXIT 2 PATTERN "unknown key 'fcm.points_per_radus'"
              ARGS compare ${_cc}/single_sphere.ini --backends fcm,fcm --run-set 2:fcm.points_per_radus=4)
susp_cli_test(NAME crossval_typo_key EXIT 2
              PATTERN "typo_key.ini:10: unknown key 'time.stepz' \\(did you mean 'time.steps'"
              ARGS compare ${_cc}/typo_key.ini --backends fcm,self)
susp_cli_test(NAME crossval_bad_factor EXIT 2 PATTERN "--refine-factor 0.5: expected a number in .1, 4."
              ARGS compare ${_cc}/single_sphere.ini --refine-factor 0.5)
susp_cli_test(NAME crossval_nothing EXIT 2 PATTERN "nothing to compare: 1 of the 2 runs could be solved"
              ARGS compare ${_cc}/single_sphere.ini --backends fcm,toy --out ${_co}/nothing)
susp_cli_test(NAME crossval_help EXIT 0 PATTERN "usage: susp compare CASE .--backends" ARGS help compare)
susp_cli_test(NAME crossval_help_flag EXIT 0 PATTERN "--run-set K:key=value" ARGS compare --help)
# 1 and 2 ranks give the same compare.json (round-off)
add_test(NAME cli.crossval_ranks
         COMMAND /usr/bin/python3 ${_cs}/test_crossval_ranks.py ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:susp>
                 ${_cc}/crossval_three.ini ${_co}/ranks)
set_tests_properties(cli.crossval_ranks PROPERTIES LABELS "mpi" PROCESSORS 2 ENVIRONMENT "${SUSP_TEST_ENV}")
# susp verify (issue 14): a frame of a small FCM run against its refined reference; the error
# shrinks when the production grid is refined; stored vs re-solved; files and summary.json
susp_crossval_script(crossval_verify validation test_crossval_verify.py
                     ${_cc}/crossval_verify8.ini ${_co}/verify)
# bad frame, missing or foreign file, no --frame, the GMLS memory refusal: exit 2 before work
if(TARGET susp_gmls)
  susp_crossval_script(crossval_verify_gmls validation test_crossval_verify_gmls.py
                       ${_cc}/crossval_verify8.ini ${_co}/verify_gmls)
endif()
susp_crossval_script(crossval_verify_refusals validation test_crossval_verify_refusals.py
                     ${_cc}/crossval_verify8.ini ${_co}/verify_refusals)
susp_cli_test(NAME crossval_verify_missing EXIT 2 PATTERN "cannot read run file 'no/such/run.h5'"
              ARGS verify no/such/run.h5 --frame 0)
susp_cli_test(NAME crossval_verify_help EXIT 0 PATTERN "usage: susp verify RUN.h5 --frame K"
              ARGS help verify)
susp_cli_test(NAME crossval_verify_help_flag EXIT 0 PATTERN "--refine-factor F"
              ARGS verify --help)
# susp plan and scene.backend = auto by the predicted accuracy and cost; scene.tolerance checked
if(TARGET susp_gmls)
  set(_plan_gmls "")
else()
  set(_plan_gmls nogmls)
endif()
susp_crossval_script(crossval_plan validation test_crossval_plan.py
                     ${CMAKE_SOURCE_DIR}/cases/default.ini ${_cc}/crossval_dense_box.ini
                     ${CMAKE_SOURCE_DIR}/cases/gmls_spheroid_shear.ini
                     ${CMAKE_SOURCE_DIR}/cases/gmls_pipe_sphere.ini ${_co}/plan ${_plan_gmls})
susp_cli_test(NAME crossval_tolerance_range EXIT 2
              PATTERN "crossval_bad_tolerance.ini:4: .*scene.tolerance"
              ARGS plan ${_cc}/crossval_bad_tolerance.ini)
susp_cli_test(NAME crossval_tolerance_set EXIT 2 PATTERN "scene.tolerance"
              ARGS check ${_cc}/single_sphere.ini --set scene.tolerance=0)
# study 4's perturbed BCC box (scripts/crossval_clusters --lattice bcc): geometry and the CSV case
susp_crossval_script(crossval_bcc unit test_crossval_bcc.py ${CMAKE_SOURCE_DIR}/scripts/crossval_clusters
                     ${_co}/bcc)
susp_cli_test(NAME crossval_plan_help EXIT 0 PATTERN "usage: susp plan CASE" ARGS plan --help)
# susp verify on 1 and 2 ranks: the same verify_frame1.json (round-off)
add_test(NAME cli.crossval_verify_ranks
         COMMAND /usr/bin/python3 ${_cs}/test_crossval_verify_ranks.py ${MPIEXEC_EXECUTABLE}
                 $<TARGET_FILE:susp> ${_cc}/crossval_verify8.ini ${_co}/verify_ranks)
set_tests_properties(cli.crossval_verify_ranks PROPERTIES LABELS "mpi" PROCESSORS 2
                     ENVIRONMENT "${SUSP_TEST_ENV}")
