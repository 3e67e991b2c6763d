# tests: gtest suites mirroring the source folders; run with ctest.
include(GoogleTest)

# dpw_test(NAME SOURCES... [LIBS libs...]): a gtest executable registered with ctest.
function(dpw_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  if(DPW_SANITIZE)
    # The tests' own code unoptimised under the sanitizers (a fifth of the compile time of
    # -O1 with ASan); the code under test keeps the build's level.
    target_compile_options(${name} PRIVATE -O0)
  endif()
endfunction()

add_subdirectory(common)
add_subdirectory(envs)
add_subdirectory(idl)
add_subdirectory(worker)
add_subdirectory(coordinator)
add_subdirectory(integration)
add_subdirectory(scripts)
if(DPW_HEAVY_TESTS)
  add_subdirectory(python)
  add_subdirectory(slurm)
endif()
