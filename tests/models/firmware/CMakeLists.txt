# Ranging firmware benches: one Board per TEST process (gtest_discover_tests), sc_start once.
dm642_add_gtest(test_firmware SOURCES test_firmware.cpp LIBS dm642_tb TIMEOUT 900)
