# stats: the statistics of results, each formula once — Student's t, the views' t95
# factor, the cells' one-pass statistics, Welch's and the paired t-test.
# Pure functions over numbers: no SQLite, no DDS. python/dpwsweep/stats.py mirrors it.
add_library(dpw_stats
  cell_stats.cc
  paired_t.cc
  student_t.cc
  t95.cc
  welch.cc
)
target_include_directories(dpw_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_stats PUBLIC dpw_common)
