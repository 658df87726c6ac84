dm642_add_gtest(model_intc SOURCES interrupt_selector_test.cpp cpu_interrupts_test.cpp
                LIBS dm642_model_intc dm642_model_c64x dm642_model_timer)
