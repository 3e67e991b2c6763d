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
add_subdirectory(tasks)
add_subdirectory(scripts)
if(DPW_HEAVY_TESTS)
  add_subdirectory(python)
  add_subdirectory(slurm)
endif()

# The docs name only paths that exist (scripts/check_doc_paths.py), and the checker's own
# test on sample text (it reports what is missing, and only that).
find_program(DPW_DOCS_PYTHON3 NAMES python3)
if(DPW_DOCS_PYTHON3)
  add_test(NAME doc_paths
           COMMAND ${DPW_DOCS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_doc_paths.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME doc_paths_checker
           COMMAND ${DPW_DOCS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_doc_paths_test.py)
  set_tests_properties(doc_paths doc_paths_checker PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 60)
endif()
