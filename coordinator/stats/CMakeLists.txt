# stats: the statistics of results — Student's t, Welch's test, confidence intervals.
# Pure functions over numbers: no SQLite, no DDS.
add_library(dpw_stats
  student_t.cc
  welch.cc
)
target_include_directories(dpw_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_stats PUBLIC dpw_common)
