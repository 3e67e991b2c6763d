# tests of envs/
dpw_test(treasure_hunt_test treasure_hunt_test.cc LIBS dpw_envs)
dpw_test(env_conformance_test env_conformance_test.cc LIBS dpw_room3d dpw_chain_task)
dpw_test(room3d_motion_test room3d_motion_test.cc LIBS dpw_envs)
dpw_test(room3d_env_test room3d_env_test.cc LIBS dpw_worker dpw_room3d)
dpw_test(room3d_renderer_test room3d_renderer_test.cc LIBS dpw_room3d)
dpw_test(room3d_features_test room3d_features_test.cc LIBS dpw_room3d)
dpw_test(room3d_media_test room3d_media_test.cc LIBS dpw_room3d opencv_imgcodecs opencv_videoio)
