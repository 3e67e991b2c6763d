# service: the sweep service — the scheduler (pure), the event loop that runs a sweep
# (sweep_runner), the DDS edge and intake, the local workers, the progress line. Writes
# results through the store's writer; reads nothing of analysis/ or dashboard/.
add_library(dpw_scheduler scheduler.cc)
target_include_directories(dpw_scheduler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_scheduler PUBLIC dpw_common)

# The intake of samples (part of the DDS edge): pure conversions, apart so that the fuzz
# target links them alone.
add_library(dpw_coordinator_intake dds_intake.cc)
target_link_libraries(dpw_coordinator_intake PUBLIC dpw_idl dpw_common)

add_library(dpw_service
  dds_edge.cc
  local_workers.cc
  progress.cc
  sweep_runner.cc
)
target_link_libraries(dpw_service PUBLIC dpw_scheduler dpw_coordinator_intake dpw_store dpw_spec
                                  dpw_idl dpw_security dpw_common)
