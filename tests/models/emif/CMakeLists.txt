# EMIF model benches: one bench per TEST, sc_start once (each TEST runs in its own process).
dm642_add_gtest(model_emif
    SOURCES emif_stream_test.cpp traffic_test.cpp
    LIBS dm642_model_emif)
