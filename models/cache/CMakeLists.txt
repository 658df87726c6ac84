# dm642_cache_tags: the L1D/L2 tag model and streaming miss estimate, plain C++ with no
# SystemC, so the C64x cost model can link it on its own.
add_library(dm642_cache_tags STATIC
    cache_tags.cpp
)
target_include_directories(dm642_cache_tags PUBLIC ${PROJECT_SOURCE_DIR})
dm642_target(dm642_cache_tags)

# dm642_model_cache: the SystemC L2 controller (L2 SRAM, L2 cache line fills through the EMIF).
add_library(dm642_model_cache STATIC
    l2_controller.cpp
)
target_link_libraries(dm642_model_cache PUBLIC dm642_cache_tags dm642_model_core
                                               dm642_model_sdram)
dm642_target(dm642_model_cache)
