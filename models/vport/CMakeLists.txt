# DM642 video port capture (channel A, 8-bit BT.656). half_scale and sample_split are plain
# C++ for unit tests.
add_library(dm642_model_vport STATIC half_scale.cpp sample_split.cpp video_port.cpp)
target_link_libraries(dm642_model_vport PUBLIC dm642_model_core dm642_model_tvp5150)
dm642_target(dm642_model_vport)
