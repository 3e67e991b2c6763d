# envs/room3d: the 3-D room task's renderer (OSMesa) and image features (OpenCV). A
# separate library from dpw_envs: the coordinator links dpw_envs and never OSMesa.
# GL comes from PkgConfig::OSMESA only (libOSMesa exports the gl* entry points); linking
# libGL/libOpenGL/GLU as well gives black frames with no error.
add_library(dpw_room3d
  renderer.cc
  features.cc
)
target_include_directories(dpw_room3d PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_room3d
  PUBLIC dpw_common Eigen3::Eigen opencv_core
  PRIVATE PkgConfig::OSMESA opencv_imgproc
)
