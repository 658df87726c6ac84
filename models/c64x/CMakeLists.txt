# C64x: the cycle cost model (plain C++, no SystemC, so it can be validated and unit-tested
# on its own) and the SystemC core that runs firmware threads and charges their cycles.
add_library(dm642_c64x_cost STATIC
    cost_model.cpp
    imglib_reference.cpp
    ranging_costs.cpp
)
target_include_directories(dm642_c64x_cost PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dm642_c64x_cost PUBLIC dm642_kernels)
dm642_target(dm642_c64x_cost)

add_library(dm642_model_c64x STATIC
    core.cpp
)
target_link_libraries(dm642_model_c64x PUBLIC dm642_model_core dm642_model_intc dm642_c64x_cost)
dm642_target(dm642_model_c64x)
