# tests: gtest suites mirroring the source folders; run with ctest.
include(GoogleTest)

function(dpw_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dpw_worker GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
