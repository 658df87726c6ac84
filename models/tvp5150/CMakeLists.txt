# Camera source + TVP5150 BT.656 encoder. The codec (bt656.*) is plain C++ so unit tests and
# fuzzers can use it without SystemC; the camera module is the SystemC side.
add_library(dm642_bt656 STATIC bt656.cpp)
target_include_directories(dm642_bt656 PUBLIC ${PROJECT_SOURCE_DIR})
dm642_target(dm642_bt656)

# The PAL fit is plain C++ + OpenCV too: tools such as make_bt656_capture link it without
# SystemC, whose shared library would otherwise demand an sc_main at link time.
add_library(dm642_pal_fit STATIC pal_fit.cpp)
target_link_libraries(dm642_pal_fit PUBLIC dm642_bt656 dm642_opencv)
dm642_target(dm642_pal_fit)

add_library(dm642_model_tvp5150 STATIC frame_cache.cpp camera.cpp)
target_link_libraries(dm642_model_tvp5150 PUBLIC dm642_pal_fit dm642_model_core dm642_opencv)
dm642_target(dm642_model_tvp5150)
