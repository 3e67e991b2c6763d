# tests of coordinator/adaptive/ (the pure decision core of adaptive sweeps)
dpw_test(adaptive_spec_test adaptive_spec_test.cc LIBS dpw_adaptive)
dpw_test(holm_test holm_test.cc LIBS dpw_adaptive)
dpw_test(racing_test racing_test.cc LIBS dpw_adaptive)
dpw_test(halving_test halving_test.cc LIBS dpw_adaptive)
dpw_test(decision_record_test decision_record_test.cc LIBS dpw_adaptive)
# bench/adaptive_rank_stability.py (halving's limits, docs/adaptive.md) on synthetic DBs
find_program(DPW_RANK_PYTHON3 NAMES python3)
if(DPW_RANK_PYTHON3)
  add_test(NAME adaptive_rank_stability_test
           COMMAND ${DPW_RANK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_rank_stability_test.py
                   ${PROJECT_SOURCE_DIR}/bench/adaptive_rank_stability.py)
endif()
