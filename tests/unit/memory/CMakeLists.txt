# Memory-system unit tests: direct calls, no sc_start (DESIGN.md 6).
dm642_add_gtest(unit_memory
    SOURCES memory_test.cpp sdram_test.cpp emif_registers_test.cpp cache_tags_test.cpp
            l2_registers_test.cpp
    LIBS dm642_model_emif dm642_model_cache)
