# The three DM642 32-bit timers (CPU/8 clock, period interrupts TINT0-2).
add_library(dm642_model_timer STATIC
    timer.cpp
)
target_link_libraries(dm642_model_timer PUBLIC dm642_model_core)
dm642_target(dm642_model_timer)
