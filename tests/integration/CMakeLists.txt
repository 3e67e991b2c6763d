# Integration tests: real processes, loopback DDS, a real SQLite file.
add_library(dpw_sweep_fixture STATIC sweep_fixture.cc ../support/subprocess.cc)
target_link_libraries(dpw_sweep_fixture PUBLIC dpw_store dpw_worker dpw_envs dpw_idl GTest::gtest
                                        SQLite::SQLite3)
target_compile_definitions(dpw_sweep_fixture PUBLIC
  DPW_COORDINATOR_BIN="$<TARGET_FILE:dpw-coordinator>"
  DPW_WORKER_BIN="$<TARGET_FILE:dpw-worker>")

dpw_test(sweep_test sweep_test.cc LIBS dpw_sweep_fixture)
add_dependencies(sweep_test dpw-coordinator dpw-worker)

dpw_test(bad_samples_test bad_samples_test.cc LIBS dpw_sweep_fixture dpw_worker_service)
add_dependencies(bad_samples_test dpw-coordinator dpw-worker)

# The three DDS edges in one process: per-worker assignment partitions.
dpw_test(assignment_routing_test assignment_routing_test.cc LIBS dpw_coordinator dpw_worker_service dpw_envs)

# A hostile participant (tests/support/hostile_peer) against real sweeps.
add_library(dpw_hostile_peer STATIC ../support/hostile_peer.cc)
target_link_libraries(dpw_hostile_peer PUBLIC dpw_idl dpw_envs dpw_common)
dpw_test(hostile_peer_test hostile_peer_test.cc LIBS dpw_sweep_fixture dpw_hostile_peer)
add_dependencies(hostile_peer_test dpw-coordinator dpw-worker)

# The results DB's edges through the commands (read-only file systems need root).
dpw_test(db_edges_test db_edges_test.cc LIBS dpw_sweep_fixture SQLite::SQLite3)
add_dependencies(db_edges_test dpw-coordinator dpw-worker)

# DDS Security with Cyclone's plugins: bundles, a secure local sweep, outsiders.
add_executable(security_probe security_probe.cc)
target_link_libraries(security_probe PRIVATE dpw_idl dpw_security)
dpw_test(security_test security_test.cc LIBS dpw_sweep_fixture)
target_compile_definitions(security_test PRIVATE
  DPW_SECURITY_PROBE_BIN="$<TARGET_FILE:security_probe>")
add_dependencies(security_test dpw-coordinator dpw-worker security_probe)

if(NOT DPW_HEAVY_TESTS)
  return()
endif()
# --- heavy: run once, in the -Werror build (scripts/test.sh), not again under the
# sanitizers, where they are not built (-DDPW_HEAVY_TESTS=OFF) ---

# Long jobs checkpointed and resumed across worker deaths.
dpw_test(checkpoint_service_test checkpoint_service_test.cc LIBS dpw_sweep_fixture SQLite::SQLite3)
add_dependencies(checkpoint_service_test dpw-coordinator dpw-worker)

# scripts/reproduce.sh --small end to end (the build's binaries, a temporary folder).
add_test(NAME reproduce_small
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(reproduce_small PROPERTIES TIMEOUT 300)

# Several "hosts" in network namespaces of the test's own (needs root; skipped otherwise).
dpw_test(netns_test netns_test.cc LIBS dpw_sweep_fixture)
target_compile_definitions(netns_test PRIVATE DPW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(netns_test dpw-coordinator dpw-worker)

# Hundreds of one-slot workers, on loopback and over 8 namespace hosts.
# Each runs alone (RUN_SERIAL): 256 processes beside another test's on 2 cores (CI) took the
# loopback sweep past its deadline.
add_executable(many_workers_test many_workers_test.cc)
target_link_libraries(many_workers_test PRIVATE dpw_sweep_fixture SQLite::SQLite3 GTest::gtest_main
                                                GTest::gmock)
gtest_discover_tests(many_workers_test TEST_PREFIX "many_workers_test." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
add_dependencies(many_workers_test dpw-coordinator dpw-worker)

# A sweep over links that drop 20 % and 50 % of every participant's packets.
dpw_test(lossy_links_test lossy_links_test.cc LIBS dpw_sweep_fixture SQLite::SQLite3)
add_dependencies(lossy_links_test dpw-coordinator dpw-worker)

# The dashboard in headless Chromium (skips, saying why, where chromium is missing).
dpw_test(dashboard_test dashboard_test.cc LIBS dpw_sweep_fixture PkgConfig::HTTPLIB
         nlohmann_json::nlohmann_json opencv_imgcodecs)

# The sweep lifecycle (list, show, note, tag, delete), status --watch/--format json,
# unknown commands and bare usage, sweep -q.
dpw_test(lifecycle_test lifecycle_test.cc LIBS dpw_sweep_fixture SQLite::SQLite3 nlohmann_json::nlohmann_json)
add_dependencies(lifecycle_test dpw-coordinator dpw-worker)
# Sweeps that grow, specs refused for changing jobs, failed jobs retried.
dpw_test(grow_retry_test grow_retry_test.cc LIBS dpw_sweep_fixture SQLite::SQLite3)
add_dependencies(grow_retry_test dpw-coordinator dpw-worker)
