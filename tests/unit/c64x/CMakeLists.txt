# The C64x cycle cost model: plain C++ (no SystemC kernel), validated against TI's formulas.
file(GLOB c64x_cost_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_cost*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_imglib*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_ranging*.cpp)
foreach(source IN LISTS c64x_cost_tests)
    get_filename_component(name ${source} NAME_WE)
    dm642_add_gtest(c64x_${name} SOURCES ${source} LIBS dm642_c64x_cost)
endforeach()
# The mapping from the platform parameters needs the parameter layer (no sc_start).
dm642_add_gtest(c64x_config_cost_params SOURCES config_cost_params.cpp
                LIBS dm642_c64x_cost dm642_model_core)
