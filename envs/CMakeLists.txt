# envs: the environment interface and the environments (the only code that touches
# OSMesa and OpenCV).
add_library(dpw_envs
  task_registry.cc
  treasure_hunt/treasure_hunt.cc
  room3d/room3d_config.cc
  room3d/room3d_motion.cc
)
target_include_directories(dpw_envs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_envs PUBLIC dpw_common)
add_subdirectory(room3d)
