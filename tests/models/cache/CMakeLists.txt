# L2 controller benches (L2 SRAM, L2 cache line fills through the EMIF): sc_start once per TEST.
dm642_add_gtest(model_cache
    SOURCES l2_controller_test.cpp
    LIBS dm642_model_cache dm642_model_emif)
