# tests of common/
dpw_test(rng_test rng_test.cc LIBS dpw_common)
dpw_test(param_test param_test.cc LIBS dpw_common)
dpw_test(curve_test curve_test.cc LIBS dpw_common)
dpw_test(job_id_test job_id_test.cc LIBS dpw_envs)
dpw_test(sweep_spec_test sweep_spec_test.cc LIBS dpw_envs)
dpw_test(det_math_test det_math_test.cc LIBS dpw_common)
dpw_test(heartbeat_test heartbeat_test.cc LIBS dpw_common)
