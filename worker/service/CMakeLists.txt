# service: the serving side — the DDS edge, the decoding of assignments, the slot threads
# and their queue, one attempt of a job on a slot.

# Decoding of assignment samples (part of the DDS edge), apart so that the fuzz target
# links it without the learner or OSMesa.
add_library(dpw_worker_decode assignment_decode.cc)
target_link_libraries(dpw_worker_decode PUBLIC dpw_idl dpw_envs dpw_common)

add_library(dpw_worker_service
  dds_edge.cc
  run_attempt.cc
  task_queue.cc
  worker_loop.cc
  worker_service.cc
)
target_link_libraries(dpw_worker_service PUBLIC dpw_worker dpw_worker_decode dpw_idl dpw_security Threads::Threads)
