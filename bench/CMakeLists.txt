# bench: programs that print performance figures (never timed tests).
add_executable(dpw-bench-learner bench_learner.cc)
target_link_libraries(dpw-bench-learner PRIVATE dpw_worker)
add_executable(dpw-bench-room3d bench_room3d.cc)
target_link_libraries(dpw-bench-room3d PRIVATE dpw_worker dpw_room3d PkgConfig::OSMESA)
add_executable(dpw-bench-checkpoint bench_checkpoint.cc)
target_link_libraries(dpw-bench-checkpoint PRIVATE dpw_worker)
