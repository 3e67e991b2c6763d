# adaptive: the pure decision core of adaptive sweeps (issue 21) — racing over seeds and
# successive halving over episodes. Given results in, decisions out: no I/O, no DDS, no
# SQLite, no clock. Not wired into the scheduler, the store or the CLI yet (docs/adaptive.md).
add_library(dpw_adaptive
  adaptive_spec.cc
  decision_record.cc
  halving.cc
  holm.cc
  racing.cc
  verdict.cc
)
target_include_directories(dpw_adaptive PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_adaptive PUBLIC dpw_common dpw_stats)
