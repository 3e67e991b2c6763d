# worker: the learner (learner/), the job side (job/: runner, episode loop, checkpoints),
# the room3d module (room3d/), the serving side (service/: DDS edge, slots, queue) and
# the commands (commands/); dpw-worker.
add_subdirectory(learner)
add_subdirectory(job)
add_subdirectory(room3d)
add_subdirectory(service)
add_subdirectory(commands)

add_executable(dpw-worker main.cc)
dpw_cold_sources(main.cc)
target_link_libraries(dpw-worker PRIVATE dpw_worker_commands)
install(TARGETS dpw-worker RUNTIME DESTINATION bin)
