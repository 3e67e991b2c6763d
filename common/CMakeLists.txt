# common: plain C++ shared by both roles (no DDS, no SQLite, no rendering).
add_library(dpw_common
  attempt_report.cc
  curve.cc
  det_math.cc
  did_you_mean.cc
  heartbeat.cc
  job.cc
  job_id.cc
  learner_params.cc
  logging.cc
  param.cc
  partial_file.cc
  quote.cc
  rng.cc
  self_path.cc
  format_seconds.cc
)
target_include_directories(dpw_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(dpw_common PUBLIC cxx_std_17)
target_link_libraries(dpw_common PUBLIC tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt)
add_subdirectory(security)
