# analysis: what the results DB says, for people and scripts — results and status reports,
# comparisons and their statistics, plots. Depends on the store only (no DDS, no envs).
add_library(dpw_analysis
  compare.cc
  failure_list.cc
  grid_keys.cc
  plot.cc
  report.cc
  status_report.cc
  table.cc
  text_format.cc
)
dpw_cold_sources(compare.cc failure_list.cc grid_keys.cc plot.cc report.cc status_report.cc
                 table.cc text_format.cc)
target_include_directories(dpw_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_analysis PUBLIC dpw_store dpw_stats dpw_spec dpw_common nlohmann_json::nlohmann_json)
