# One bench per test process (each TEST builds its bench and calls sc_start once).
dm642_add_gtest(test_edma_model SOURCES test_edma_model.cpp LIBS dm642_model_edma)
