# The test-only task chain (chain/): registered by its own files alone. Test-only builds of
# dpw-worker and dpw-coordinator link it beside the built-in tasks.
add_library(dpw_chain_task OBJECT chain/chain.cc)
target_include_directories(dpw_chain_task PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_chain_task PUBLIC dpw_common)
add_library(dpw_chain_runner OBJECT chain/chain_runner.cc)
target_include_directories(dpw_chain_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_chain_runner PUBLIC dpw_learner dpw_common)

add_executable(dpw-worker-chain ${PROJECT_SOURCE_DIR}/worker/main.cc)
target_link_libraries(dpw-worker-chain PRIVATE dpw_worker_commands dpw_chain_task dpw_chain_runner)
add_executable(dpw-coordinator-chain ${PROJECT_SOURCE_DIR}/coordinator/main.cc)
target_link_libraries(dpw-coordinator-chain PRIVATE dpw_coordinator dpw_chain_task)

# In process: the registration, runs, checkpoints, the store's columns and stale views.
dpw_test(chain_task_test chain_task_test.cc
         LIBS dpw_worker dpw_store dpw_chain_task dpw_chain_runner SQLite::SQLite3)

# Real processes: run-one and a local sweep of chain jobs through the test-only binaries
# (the fixture compiled again, pointing at them), after a sweep of the regular build.
dpw_test(chain_sweep_test chain_sweep_test.cc ../integration/sweep_fixture.cc
         ../support/subprocess.cc
         LIBS dpw_store dpw_worker dpw_envs dpw_idl dpw_chain_task dpw_chain_runner
              SQLite::SQLite3)
target_compile_definitions(chain_sweep_test PRIVATE
  DPW_COORDINATOR_BIN="$<TARGET_FILE:dpw-coordinator-chain>"
  DPW_WORKER_BIN="$<TARGET_FILE:dpw-worker-chain>"
  DPW_PLAIN_COORDINATOR_BIN="$<TARGET_FILE:dpw-coordinator>")
add_dependencies(chain_sweep_test dpw-coordinator-chain dpw-worker-chain dpw-coordinator dpw-worker)
