# The ranging algorithm of the paper in plain C++17 with OpenCV types; no SystemC here, so the
# same code runs natively in `dm642tb range` and as firmware kernels on the modelled C64x.
# Every .cpp in this folder belongs to the library.
file(GLOB DM642_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dm642_kernels STATIC ${DM642_KERNEL_SOURCES})
target_include_directories(dm642_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dm642_kernels PUBLIC dm642_opencv yaml-cpp nlohmann_json::nlohmann_json)
# The kernels are the hot path of both the host pipeline and the simulation.
target_compile_options(dm642_kernels PRIVATE -O3)
dm642_target(dm642_kernels)
