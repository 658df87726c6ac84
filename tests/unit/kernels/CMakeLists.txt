# One executable per test_*.cpp, each linking the kernels (no SystemC involved).
file(GLOB kernel_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source IN LISTS kernel_tests)
    get_filename_component(name ${source} NAME_WE)
    dm642_add_gtest(kernels_${name} SOURCES ${source} LIBS dm642_kernels)
endforeach()
