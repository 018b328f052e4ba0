# The backend registry and the front end seen from the command line (common/backend_registry.c).
set(C ${CMAKE_CURRENT_SOURCE_DIR}/cases)
# `susp version` lists the built backends only (no GMLS Stokes backend exists yet).
if(TARGET susp_gmls)
  set(_built "self fcm gmls")
else()
  set(_built "self fcm")
endif()
susp_cli_test(NAME version_backends EXIT 0 PATTERN "^backends: ${_built}$" ARGS version)
# Every registry row in `susp help scene.backend`, a row not built with how to enable it.
susp_cli_test(NAME help_backend_rows EXIT 0 PATTERN "toy +any +not built: test-only: built into susp_registry_test" ARGS help scene.backend)
susp_cli_test(NAME help_backend_fcm_rows EXIT 0 PATTERN "fcm +channel +force coupling" ARGS help scene.backend)
# A backend that is not built: exit 2, naming how to enable it.
susp_cli_test(NAME err_backend_not_built EXIT 2 PATTERN "hint: test-only: built into susp_registry_test when CMake has -DSUSP_TEST_TOY_BACKEND=ON" ARGS check ${C}/single_sphere.ini --set scene.backend=toy)
# A key of a module the case does not use: a warning in check and in run, exit 2 with --strict.
susp_cli_test(NAME unused_key_check EXIT 0 PATTERN "--set: key 'gmls.order' belongs to module 'gmls', which this case does not use \\(backend self\\)" ARGS check ${C}/good.ini --set gmls.order=3)
susp_cli_test(NAME unused_key_run EXIT 0 PATTERN "key 'fcm.fft_planner' belongs to module 'fcm', which this case does not use \\(backend self\\)" ARGS run ${C}/good.ini --set fcm.fft_planner=estimate --out ${CMAKE_CURRENT_BINARY_DIR}/unused_key_run)
susp_cli_test(NAME unused_key_strict EXIT 2 PATTERN "key 'gmls.order'.*no active module reads \\(--strict\\)" ARGS check ${C}/good.ini --set gmls.order=3 --strict)
susp_cli_test(NAME unused_key_strict_run EXIT 2 PATTERN "key 'gmls.order'.*no active module reads \\(--strict\\)" ARGS run ${C}/good.ini --set gmls.order=3 --strict --out ${CMAKE_CURRENT_BINARY_DIR}/unused_key_strict)
susp_cli_test(NAME used_key_strict EXIT 0 PATTERN "valid" ARGS check ${C}/good.ini --set scene.backend=fcm --set fcm.fft_planner=estimate --strict)
