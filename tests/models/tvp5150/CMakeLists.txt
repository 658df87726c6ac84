# Camera bench: one bench per executable, sc_start once.
dm642_add_gtest(test_camera_frame_cache SOURCES test_camera_frame_cache.cpp
                LIBS dm642_model_tvp5150 TIMEOUT 60)
dm642_add_gtest(test_camera_line_batching SOURCES test_camera_line_batching.cpp
                LIBS dm642_model_tvp5150 TIMEOUT 60)
