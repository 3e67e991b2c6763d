# libFuzzer targets (DPW_FUZZ=ON, clang): hostile input to the spec parser, parameter
# parsing, the worker's decoding of assignments and the coordinator's intake. Each links
# only the libraries it needs (no OSMesa). Run them with scripts/fuzz.sh.
function(dpw_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${F_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND DPW_FUZZ_TARGETS ${name})
  set(DPW_FUZZ_TARGETS ${DPW_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

dpw_fuzz(fuzz_spec LIBS dpw_spec dpw_envs)
# worker/job/job_options.cc compiled in: its library (dpw_worker) links the renderer.
dpw_fuzz(fuzz_params ${PROJECT_SOURCE_DIR}/worker/job/job_options.cc LIBS dpw_envs CLI11::CLI11)
dpw_fuzz(fuzz_assignment LIBS dpw_worker_decode)
dpw_fuzz(fuzz_intake LIBS dpw_coordinator_intake dpw_scheduler)
add_custom_target(fuzz_targets DEPENDS ${DPW_FUZZ_TARGETS})
