# Video path unit tests (no sc_start): BT.656 codec, 1/2 scaler, Cb Y Cr Y split, PAL fit,
# video port FIFO timing driven by direct calls.
dm642_add_gtest(test_video_bt656 SOURCES test_bt656.cpp LIBS dm642_bt656)
dm642_add_gtest(test_video_scale_fit SOURCES test_half_scale.cpp test_pal_fit.cpp
                LIBS dm642_model_vport dm642_opencv)
dm642_add_gtest(test_video_port_unit SOURCES test_video_port_unit.cpp test_byte_queue.cpp
                test_sample_split.cpp LIBS dm642_model_vport)

# libFuzzer harness for the decoder (clang only); the codec source is compiled in so the
# fuzzer's coverage instrumentation reaches it.
if(DM642_FUZZ)
    add_executable(fuzz_bt656 fuzz_bt656.cpp ${PROJECT_SOURCE_DIR}/models/tvp5150/bt656.cpp)
    target_include_directories(fuzz_bt656 PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(fuzz_bt656 PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_bt656 PRIVATE -fsanitize=fuzzer,address,undefined)
    dm642_target(fuzz_bt656)
endif()
dm642_add_gtest(test_video_camera_timing SOURCES test_camera_timing.cpp LIBS dm642_model_tvp5150)
dm642_add_gtest(test_video_frame_cache SOURCES test_frame_cache.cpp LIBS dm642_model_tvp5150)
