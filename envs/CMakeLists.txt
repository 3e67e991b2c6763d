# envs: the environment interface, the task registry and the environments (the only code
# that touches OSMesa and OpenCV).
add_library(dpw_envs
  task_registry.cc
  room3d/room3d_motion.cc
)
target_include_directories(dpw_envs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_envs PUBLIC dpw_common)

# The tasks' schema registrations (DPW_REGISTER_TASK). An object library whose objects go
# into every executable that links dpw_envs (directly or through other libraries): left in
# a static library, a file that only registers would be dropped by the linker. The
# archive holds them too, for the room3d module (PIC), which takes what it uses from
# archives only (so they stay hidden: --exclude-libs).
add_library(dpw_env_tasks OBJECT
  treasure_hunt/treasure_hunt.cc
  room3d/room3d_config.cc
)
target_include_directories(dpw_env_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_env_tasks PUBLIC dpw_common)
set_target_properties(dpw_env_tasks PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(dpw_env_tasks PRIVATE -fno-semantic-interposition)
target_sources(dpw_envs
  PRIVATE $<TARGET_OBJECTS:dpw_env_tasks>
  INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:$<TARGET_OBJECTS:dpw_env_tasks>>)
add_subdirectory(room3d)
