# The C64x cycle cost model: plain C++ (no SystemC kernel), validated against TI's formulas.
file(GLOB c64x_cost_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_cost*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_imglib*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_ranging*.cpp)
foreach(source IN LISTS c64x_cost_tests)
    get_filename_component(name ${source} NAME_WE)
    dm642_add_gtest(c64x_${name} SOURCES ${source} LIBS dm642_c64x_cost)
endforeach()
