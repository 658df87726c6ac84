# Video path unit tests (no sc_start): BT.656 codec, 1/2 scaler, PAL fit, video port FIFO
# timing driven by direct calls.
dm642_add_gtest(test_video_bt656 SOURCES test_bt656.cpp LIBS dm642_bt656)
dm642_add_gtest(test_video_scale_fit SOURCES test_half_scale.cpp test_pal_fit.cpp
                LIBS dm642_model_vport dm642_opencv)
dm642_add_gtest(test_video_port_unit SOURCES test_video_port_unit.cpp LIBS dm642_model_vport)
