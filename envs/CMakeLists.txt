# envs: the environment interface, the task registry and the environments (the only code
# that touches OSMesa and OpenCV).
add_library(dpw_envs
  task_registry.cc
  room3d/room3d_motion.cc
)
target_include_directories(dpw_envs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_envs PUBLIC dpw_common)

# The tasks' registrations, two object libraries that each task's own CMakeLists.txt adds
# its files to (docs/design.md §4.3): a file that only registers, left in a static
# library, would be dropped by the linker.
# - dpw_env_tasks, the schemas (DPW_REGISTER_TASK): its objects go into every executable
#   that links dpw_envs (directly or through other libraries). The archive holds them
#   too, for the room3d module (PIC), which takes what it uses from archives only (so they
#   stay hidden: --exclude-libs).
# - dpw_worker_tasks, the runners (DPW_REGISTER_TASK_RUNNER): into every executable that
#   links dpw_worker (worker/job/CMakeLists.txt).
add_library(dpw_env_tasks OBJECT)
target_include_directories(dpw_env_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_env_tasks PUBLIC dpw_common)
set_target_properties(dpw_env_tasks PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(dpw_env_tasks PRIVATE -fno-semantic-interposition)
target_sources(dpw_envs
  PRIVATE $<TARGET_OBJECTS:dpw_env_tasks>
  INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:$<TARGET_OBJECTS:dpw_env_tasks>>)
add_library(dpw_worker_tasks OBJECT)
target_include_directories(dpw_worker_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_worker_tasks PUBLIC dpw_learner dpw_common)

# Each task's folder: envs/<task>/CMakeLists.txt adds its schema file to dpw_env_tasks and
# its runner file to dpw_worker_tasks. A new task is a new folder; nothing here names it.
file(GLOB task_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT task_lists)
foreach(list_file IN LISTS task_lists)
  get_filename_component(task_dir ${list_file} DIRECTORY)
  add_subdirectory(${task_dir})
endforeach()
