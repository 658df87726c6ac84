# SDRAM device timing (banks, open rows, CAS, tRCD, tRP, tRC, refresh): plain C++, driven by
# the EMIF model.
add_library(dm642_model_sdram STATIC
    sdram.cpp
)
target_link_libraries(dm642_model_sdram PUBLIC dm642_model_core)
dm642_target(dm642_model_sdram)
