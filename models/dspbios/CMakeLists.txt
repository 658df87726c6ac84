# DSP/BIOS layer (HWI/SWI/TSK/IDL, SEM, MBX, CLK) on the C64x core model.
add_library(dm642_model_dspbios STATIC
    os.cpp
)
target_link_libraries(dm642_model_dspbios PUBLIC dm642_model_c64x dm642_model_timer
                                                 dm642_model_intc)
dm642_target(dm642_model_dspbios)
