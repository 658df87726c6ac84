# Board integration benches: one Board per TEST process (gtest_discover_tests), sc_start once.
dm642_add_gtest(test_board_address_map SOURCES test_board_address_map.cpp
                LIBS dm642_model_board TIMEOUT 60)
dm642_add_gtest(test_board_capture SOURCES test_board_capture.cpp LIBS dm642_model_board
                TIMEOUT 600)
