# Camera source + TVP5150 BT.656 encoder. The codec (bt656.*) is plain C++ so unit tests and
# fuzzers can use it without SystemC; the camera module is the SystemC side.
add_library(dm642_bt656 STATIC bt656.cpp)
target_include_directories(dm642_bt656 PUBLIC ${PROJECT_SOURCE_DIR})
dm642_target(dm642_bt656)

add_library(dm642_model_tvp5150 STATIC pal_fit.cpp frame_cache.cpp camera.cpp)
target_link_libraries(dm642_model_tvp5150 PUBLIC dm642_bt656 dm642_model_core dm642_opencv)
dm642_target(dm642_model_tvp5150)
