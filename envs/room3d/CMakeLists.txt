# envs/room3d: the 3-D room task's renderer (OSMesa), image features (OpenCV) and the
# environment. A separate library from dpw_envs: the coordinator links dpw_envs (which
# holds the task's schema and pure motion, room3d_config.cc and room3d_motion.cc) and
# never OSMesa.
# GL comes from PkgConfig::OSMESA only (libOSMesa exports the gl* entry points); linking
# libGL/libOpenGL/GLU as well gives black frames with no error.
# The task's registrations: its schema (room3d_config.cc) in every program, its runner
# (worker/room3d/room3d_task.cc: it loads the room3d module, worker/room3d/) in dpw-worker.
target_sources(dpw_env_tasks PRIVATE room3d_config.cc)
target_sources(dpw_worker_tasks PRIVATE ${PROJECT_SOURCE_DIR}/worker/room3d/room3d_task.cc)

add_library(dpw_room3d
  renderer.cc
  features.cc
  room3d.cc
  trajectory_media.cc
  media_io_loader.cc
)
target_include_directories(dpw_room3d PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_room3d
  PUBLIC dpw_envs dpw_common Eigen3::Eigen opencv_core
  PRIVATE PkgConfig::OSMESA opencv_imgproc ${CMAKE_DL_LIBS}
)
# Writing videos and PNGs (imgcodecs, videoio: ~240 shared objects) lives in a module
# that trajectory_media loads on first use, so that every other dpw-worker start (a
# sweep's workers) does not pay for loading them (media_io.h).
add_library(dpw_room3d_media_io MODULE media_io.cc)
target_include_directories(dpw_room3d_media_io PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_room3d_media_io PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
add_dependencies(dpw_room3d dpw_room3d_media_io)
target_compile_definitions(dpw_room3d PRIVATE
  DPW_MEDIA_MODULE_PATH="$<TARGET_FILE:dpw_room3d_media_io>")
# Installed beside the executables' bin/ (bin/../lib), where media_io_loader looks.
install(TARGETS dpw_room3d_media_io LIBRARY DESTINATION lib)
