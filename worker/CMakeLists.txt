# worker: the learner, the job runner, the worker's DDS side; dpw-worker.
add_subdirectory(learner)

add_library(dpw_worker
  checkpoint.cc
  checkpoint_file.cc
  job_options.cc
  job_runner.cc
  render_command.cc
  run_one_command.cc
)

# Decoding of assignment samples (part of the DDS edge), apart so that the fuzz target
# links it without the learner or OSMesa.
add_library(dpw_worker_decode assignment_decode.cc)
target_link_libraries(dpw_worker_decode PUBLIC dpw_idl dpw_envs dpw_common)

# The serving side: DDS edge, slot threads, the serve command.
add_library(dpw_worker_service
  dds_edge.cc
  run_attempt.cc
  serve_command.cc
  task_queue.cc
  worker_loop.cc
  worker_service.cc
)
target_link_libraries(dpw_worker_service PUBLIC dpw_worker dpw_worker_decode dpw_idl dpw_security Threads::Threads)
target_include_directories(dpw_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_worker PUBLIC dpw_learner dpw_envs dpw_room3d dpw_common CLI11::CLI11
                                 PRIVATE nlohmann_json::nlohmann_json)

add_executable(dpw-worker main.cc)
target_link_libraries(dpw-worker PRIVATE dpw_worker_service)
install(TARGETS dpw-worker RUNTIME DESTINATION bin)
