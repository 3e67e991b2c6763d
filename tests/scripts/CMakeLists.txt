# The repository's own checks (scripts/): no function over 80 lines (docs/design.md §10) and
# no DDS header in the sweep runner's header or the commands (§2), each with its unit test.
find_program(DPW_CHECK_PYTHON3 NAMES python3)
if(NOT DPW_CHECK_PYTHON3)
  message(STATUS "python3 not found: the source checks are not registered")
  return()
endif()

add_test(NAME function_length
         COMMAND ${DPW_CHECK_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py
                 --root ${PROJECT_SOURCE_DIR}
                 --allow ${PROJECT_SOURCE_DIR}/scripts/function_length_allow.txt)
add_test(NAME function_length_unit
         COMMAND ${DPW_CHECK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length_test.py)
add_test(NAME dds_includes
         COMMAND ${DPW_CHECK_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_dds_includes.py
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME dds_includes_unit
         COMMAND ${DPW_CHECK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_dds_includes_test.py)
# The adaptive-sweep benchmark's arithmetic (bench/adaptive/: regret, rank, the CI check on
# synthetic truths); needs neither a build nor R nor Optuna.
add_test(NAME bench_adaptive_selftest
         COMMAND ${DPW_CHECK_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/adaptive/scoring_test.py)
set_tests_properties(function_length function_length_unit dds_includes dds_includes_unit
                     bench_adaptive_selftest
                     PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 60)
