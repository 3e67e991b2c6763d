# tests of coordinator/spec/
dpw_test(sweep_spec_test sweep_spec_test.cc LIBS dpw_spec dpw_envs)
dpw_test(sweep_expansion_test sweep_expansion_test.cc LIBS dpw_spec dpw_envs)
dpw_test(sobol_test sobol_test.cc LIBS dpw_spec)
dpw_test(sweep_sample_test sweep_sample_test.cc LIBS dpw_spec dpw_envs)
target_compile_definitions(sweep_sample_test PRIVATE DPW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dpw_test(spec_diff_test spec_diff_test.cc LIBS dpw_spec dpw_envs)
