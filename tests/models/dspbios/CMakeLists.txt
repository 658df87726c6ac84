dm642_add_gtest(model_dspbios SOURCES os_scheduling_test.cpp os_sync_test.cpp os_clk_mem_test.cpp os_bus_test.cpp
                LIBS dm642_model_dspbios)
