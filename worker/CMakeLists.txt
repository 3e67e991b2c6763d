# worker: the learner, the job runner, the worker's DDS side; dpw-worker.
add_subdirectory(learner)

# Checkpoint records, apart from the rest of dpw_worker: the room3d module links them too.
add_library(dpw_checkpoint checkpoint.cc)
target_include_directories(dpw_checkpoint PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_checkpoint PUBLIC dpw_learner dpw_envs dpw_common)

# The room3d module (room3d_module.h): the renderer (OSMesa, and with it LLVM), the image
# code (OpenCV) and the room3d instantiation of the job runner and render, loaded with
# dlopen on the first room3d job so that no other dpw-worker start pays for them. It holds
# its own copies of the static libraries below, hidden (only its extern "C" entry points
# are exported), so it needs them compiled as PIC.
set(DPW_ROOM3D_MODULE_LIBS dpw_checkpoint dpw_room3d dpw_envs dpw_learner dpw_common)
foreach(lib IN LISTS DPW_ROOM3D_MODULE_LIBS)
  set_property(TARGET ${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
  # Static libraries are never interposed: let the compiler inline across them as in PIE.
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
add_library(dpw_room3d_runner MODULE room3d_module.cc room3d_render.cc)
target_link_libraries(dpw_room3d_runner PRIVATE ${DPW_ROOM3D_MODULE_LIBS})
set_target_properties(dpw_room3d_runner PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                   VISIBILITY_INLINES_HIDDEN ON)
target_link_options(dpw_room3d_runner PRIVATE -Wl,--exclude-libs,ALL)
# Installed beside the executables' bin/ (bin/../lib), where room3d_module_loader looks.
install(TARGETS dpw_room3d_runner LIBRARY DESTINATION lib)

add_library(dpw_worker
  checkpoint_file.cc
  job_options.cc
  job_runner.cc
  render_command.cc
  room3d_module_loader.cc
  run_one_command.cc
)
dpw_cold_sources(job_options.cc render_command.cc run_one_command.cc serve_command.cc main.cc)
# Whatever links dpw_worker can run room3d jobs: build the module with it.
add_dependencies(dpw_worker dpw_room3d_runner)
target_compile_definitions(dpw_worker PRIVATE
  DPW_ROOM3D_MODULE_PATH="$<TARGET_FILE:dpw_room3d_runner>")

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
# No dpw_room3d here: dpw-worker never links OSMesa or OpenCV (the module does).
target_link_libraries(dpw_worker PUBLIC dpw_checkpoint dpw_learner dpw_envs dpw_common CLI11::CLI11
                                 PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

add_executable(dpw-worker main.cc)
target_link_libraries(dpw-worker PRIVATE dpw_worker_service)
install(TARGETS dpw-worker RUNTIME DESTINATION bin)
