# bench: programs that print performance figures (never timed tests).
add_executable(dpw-bench-learner bench_learner.cc)
target_link_libraries(dpw-bench-learner PRIVATE dpw_worker)
