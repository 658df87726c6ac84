# The timeline.json / waves.vcd writers of `dm642tb run` on hand-made TraceData (no sc_start).
dm642_add_gtest(trace_test_trace_format SOURCES test_trace_format.cpp LIBS dm642_tb)
