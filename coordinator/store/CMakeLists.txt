# store: the SQLite results DB (docs/design.md §8) — all of the project's SQL.
add_library(dpw_store
  results_store.cc
  store_counts.cc
  store_curves.cc
  store_jobs.cc
  store_reader.cc
  store_retry.cc
  store_writer.cc
  store_lifecycle.cc
  schema.cc
  sqlite_handle.cc
)
target_include_directories(dpw_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_store
  PUBLIC dpw_stats dpw_spec dpw_envs dpw_common SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
