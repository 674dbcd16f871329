# Included by ctest after the discovered tests (tests/CMakeLists.txt, TEST_INCLUDE_FILES): the tests that take
# longest start first, so that a fresh build folder (no Testing/Temporary/CTestCostData.txt yet) does not end with
# one of them running alone on one of the two cores (docs/performance.md, "CI budget"). COST is only an order:
# seconds under ASan + UBSan at ctest -j2, fresh clone of 2c2828a (the CI run of 2026-12-25, docs/performance.md).
# A name that no longer exists is ignored. The parameterised tests (conservative/jacobi_integral.is_constant/SCHEME,
# about 17 s each) cannot be named here: their ctest names end in the address gtest prints for GetParam().
foreach(_rotor_cost
    "periodic_orbit.switched_lag_spring_in_hover=35.54"
    "optimise.smart_spring_duty_through_the_cli=31.68"
    "optimise.sweep_over_a_smart_spring_list_element=27.37"
    "cli.trim_without_solution_exits_1=19.02"
    "periodic_orbit.shooting_equals_harmonic_balance_to_its_truncation_error=16.48"
    "codegen.numeric=16.48"
    "forward.harmonic_balance_is_a_periodic_orbit=15.16"
    "codegen.up_to_date=13.74"
    "model_keys.every_present_key_changes_each_commands_result_or_is_reported_unused=13.67"
    "model_keys.every_key_changes_a_result_or_is_refused=11.54"
    "forward.trim_beyond_the_fold_fails_with_residual=9.95"
    "periodic_orbit.rotor_trim_says_which_orbit_and_verifies_it=9.13"
    "hhc.cli_json_csv_out_and_errors=8.74"
    "failures.hover_reports_each_status=8.33"
    "floquet.rigid_flap_matches_independent_integration=8.28"
    "periodic_orbit.breakpoints_on_a_smooth_problem_change_nothing=6.99"
    "multiblade.only_multiples_of_the_blade_number_occur=6.66"
    "cli.loads_contract_csv_out_and_sweep=6.49"
    "multiblade.symbolic_equals_numeric_coleman_transformation=6.35"
    "failures.sweep_reports_max_iterations_and_non_finite=6.32"
    "cli.sweep_shards_merged_equal_single_process=6.21"
    "scheme_effects.bad_schemes_through_the_cli=6.13")
  string(REPLACE "=" ";" _rotor_cost "${_rotor_cost}")
  list(GET _rotor_cost 0 _rotor_name)
  list(GET _rotor_cost 1 _rotor_seconds)
  set_tests_properties("${_rotor_name}" PROPERTIES COST "${_rotor_seconds}")
endforeach()
