# EMIF A: CE0 SDRAM window + register block, burst timeline and per-master arbitration.
add_library(dm642_model_emif STATIC
    emif.cpp
    traffic.cpp
)
target_link_libraries(dm642_model_emif PUBLIC dm642_model_core dm642_model_sdram)
dm642_target(dm642_model_emif)
