# job: one job's run — the job runner (learner × env → curve), the episode loop, the job's
# options, checkpoint records and files. No DDS.

# Checkpoint records, apart from the rest of dpw_worker: the room3d module links them too.
add_library(dpw_checkpoint checkpoint.cc)
target_include_directories(dpw_checkpoint PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_checkpoint PUBLIC dpw_learner dpw_envs dpw_common)

add_library(dpw_worker
  checkpoint_file.cc
  job_options.cc
  job_runner.cc
  task_runner.cc
  ../room3d/room3d_module_loader.cc
)
dpw_cold_sources(job_options.cc)
target_include_directories(dpw_worker PUBLIC ${PROJECT_SOURCE_DIR})
# No dpw_room3d here: dpw-worker never links OSMesa or OpenCV (the module does).
target_link_libraries(dpw_worker PUBLIC dpw_checkpoint dpw_learner dpw_envs dpw_common CLI11::CLI11
                                 PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# The tasks' worker-side registrations (dpw_worker_tasks, envs/CMakeLists.txt; each task's
# own CMakeLists.txt adds its runner file): objects in every executable that links
# dpw_worker, directly or not (a file that only registers would be dropped from a static
# library).
target_sources(dpw_worker
  INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:$<TARGET_OBJECTS:dpw_worker_tasks>>)
