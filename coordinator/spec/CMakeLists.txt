# spec: the sweep spec (TOML) — parsing and its limits, the grid and the sampled points
# (Sobol), the expansion into jobs, the difference of two specs, the description line.
# Pure: no DDS, no SQLite; the task schemas come in through a lookup.
add_library(dpw_spec
  sobol.cc
  spec_description.cc
  spec_diff.cc
  sweep_expansion.cc
  sweep_sample.cc
  sweep_spec.cc
  toml_limits.cc
)
target_include_directories(dpw_spec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_spec PUBLIC dpw_common tomlplusplus::tomlplusplus)
