# Issue 12: the seed §2.2.1 pair in shear (scripts/study_seed_collisions,
# docs/lubrication_seed_studies.md). What is robust in the channels affordable here: from the
# seed's offset Delta_y(0) = 0.2 a, 4 a upstream, the pair swaps cross-stream sides without
# contact (the walls' swapping trajectories), for two time steps. ~1-3 min: label slow.
if(SUSP_PYTHON)
  foreach(dt 0.05 0.1)
    add_test(NAME cli.seed_pair_swap_lubric_dt${dt}
             COMMAND ${SUSP_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/study_seed_collisions
                     --runs B,E --box 8,8,16 --dt ${dt} --dz0 4 --expect-swap
                     --susp $<TARGET_FILE:susp>
                     --work ${CMAKE_CURRENT_BINARY_DIR}/seed_pair_swap_dt${dt})
    set_tests_properties(cli.seed_pair_swap_lubric_dt${dt} PROPERTIES LABELS "slow;validation"
                         ENVIRONMENT "${SUSP_TEST_ENV}")
  endforeach()
endif()
