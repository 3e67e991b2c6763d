# bench: programs that print performance figures (never timed tests).
add_executable(dpw-bench-learner bench_learner.cc)
target_link_libraries(dpw-bench-learner PRIVATE dpw_worker)
add_executable(dpw-bench-room3d bench_room3d.cc)
target_link_libraries(dpw-bench-room3d PRIVATE dpw_worker dpw_room3d PkgConfig::OSMESA)
add_executable(dpw-bench-checkpoint bench_checkpoint.cc)
target_link_libraries(dpw-bench-checkpoint PRIVATE dpw_worker)
# Start-up cost of dpw-worker against an empty program linked with libddsc only.
add_executable(dpw-startup-hello startup_hello.c)
target_link_options(dpw-startup-hello PRIVATE "LINKER:--no-as-needed")
target_link_libraries(dpw-startup-hello PRIVATE CycloneDDS::ddsc)
add_executable(dpw-startup-hello-participant startup_hello_participant.c)
target_link_libraries(dpw-startup-hello-participant PRIVATE CycloneDDS::ddsc)
add_executable(dpw-bench-startup bench_startup.cc)
target_link_libraries(dpw-bench-startup PRIVATE dpw_idl)
target_compile_definitions(dpw-bench-startup PRIVATE DPW_WORKER_BIN="$<TARGET_FILE:dpw-worker>"
  DPW_HELLO_BIN="$<TARGET_FILE:dpw-startup-hello>"
  DPW_HELLO_DDS_BIN="$<TARGET_FILE:dpw-startup-hello-participant>")
add_dependencies(dpw-bench-startup dpw-worker dpw-startup-hello dpw-startup-hello-participant)
