# One bench per test process (each TEST builds its bench and calls sc_start once).
dm642_add_gtest(test_edma_model SOURCES test_edma_model.cpp LIBS dm642_model_edma)
# EDMA through the memory engineer's EMIF/SDRAM model (needs models/emif).
if(TARGET dm642_model_emif)
    dm642_add_gtest(test_edma_emif SOURCES test_edma_emif.cpp LIBS dm642_model_edma
                    dm642_model_emif)
endif()
# Capture path: TVP5150 camera -> video port FIFOs -> this EDMA -> SDRAM (needs models/vport).
if(TARGET dm642_model_vport)
    dm642_add_gtest(test_edma_vport SOURCES test_edma_vport.cpp LIBS dm642_model_edma
                    dm642_model_vport TIMEOUT 120)
endif()
