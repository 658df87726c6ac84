# L1D/L2 tag model and streaming miss estimate (plain C++, also used by the C64x cost model)
# and the SystemC L2 controller (L2 SRAM, L2 cache line fills through the EMIF).
add_library(dm642_model_cache STATIC
    cache_tags.cpp
    l2_controller.cpp
)
target_link_libraries(dm642_model_cache PUBLIC dm642_model_core)
dm642_target(dm642_model_cache)
