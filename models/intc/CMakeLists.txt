# C64x interrupt selector (MUXH/MUXL): system events -> CPU interrupts 4..15.
add_library(dm642_model_intc STATIC
    interrupt_selector.cpp
)
target_link_libraries(dm642_model_intc PUBLIC dm642_model_core)
dm642_target(dm642_model_intc)
