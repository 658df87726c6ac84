dm642_add_gtest(model_intc SOURCES interrupt_selector_test.cpp cpu_interrupts_test.cpp
                LIBS dm642_model_intc dm642_model_c64x dm642_model_timer)
# The observer hooks of the run's trace recorder (selector edges, core IFR and spans).
dm642_add_gtest(model_intc_trace_hooks SOURCES trace_hooks_test.cpp
                LIBS dm642_model_intc dm642_model_c64x dm642_model_timer)
