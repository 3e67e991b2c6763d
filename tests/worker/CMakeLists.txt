# tests of worker/
dpw_test(nearest_index_test learner/nearest_index_test.cc LIBS dpw_learner)
dpw_test(widening_schedule_test learner/widening_schedule_test.cc LIBS dpw_learner)
dpw_test(dpw_learner_test learner/dpw_learner_test.cc LIBS dpw_learner)
dpw_test(episode_loop_test episode_loop_test.cc LIBS dpw_learner dpw_envs)
dpw_test(job_runner_test job_runner_test.cc LIBS dpw_worker)
dpw_test(run_one_test run_one_test.cc ../support/subprocess.cc LIBS dpw_common)
target_compile_definitions(run_one_test PRIVATE DPW_WORKER_BIN="$<TARGET_FILE:dpw-worker>")
add_dependencies(run_one_test dpw-worker)
