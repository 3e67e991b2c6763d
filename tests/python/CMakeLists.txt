# The Python reader (python/dpwsweep): its queries against the CLI on real small sweeps,
# its statistics against the C++ module's to the last printed digit (python_stats_mirror),
# and `pip install` of the package into a fresh venv (offline). Debian's /usr/bin/python3
# first (it has python3-pandas); -DDPW_PYTHON3=/path/to/python3 picks another.
find_program(DPW_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(DPW_PYTHON3 NAMES python3)
if(NOT DPW_PYTHON3)
  message(STATUS "python3 not found: the Python reader's tests are not registered")
  return()
endif()

add_test(NAME python_reader
         COMMAND ${DPW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/reader_test.py
                 $<TARGET_FILE:dpw-coordinator>)
set_tests_properties(python_reader PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DPW_WORKER=$<TARGET_FILE:dpw-worker>"
  TIMEOUT 300)

add_test(NAME python_reader_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${DPW_PYTHON3}
                 ${PROJECT_SOURCE_DIR}/python)
set_tests_properties(python_reader_install PROPERTIES TIMEOUT 300)

add_test(NAME python_stats_mirror
         COMMAND ${DPW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/stats_mirror_test.py
                 $<TARGET_FILE:dpw-coordinator>)
set_tests_properties(python_stats_mirror PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DPW_WORKER=$<TARGET_FILE:dpw-worker>"
  TIMEOUT 300)
