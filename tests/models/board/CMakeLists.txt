# Board integration benches: one Board per TEST process (gtest_discover_tests), sc_start once.
dm642_add_gtest(test_board_address_map SOURCES test_board_address_map.cpp
                LIBS dm642_model_board TIMEOUT 60)
dm642_add_gtest(test_board_capture SOURCES test_board_capture.cpp LIBS dm642_model_board
                TIMEOUT 600)
dm642_add_gtest(test_board_faults SOURCES test_board_faults.cpp LIBS dm642_model_board
                TIMEOUT 120)
# The generator of the shipped raw captures (traces/bt656), and the check that they are its
# output.
add_executable(make_bt656_capture make_bt656_capture.cpp)
target_link_libraries(make_bt656_capture PRIVATE dm642_pal_fit)
dm642_target(make_bt656_capture)
dm642_add_gtest(test_board_bt656 SOURCES test_board_bt656.cpp LIBS dm642_model_board TIMEOUT 120)
