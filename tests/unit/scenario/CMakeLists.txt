# The scenario loader: shipped traces, the malformed corpus, config precedence, traffic CSV.
dm642_add_gtest(scenario_test_scenario SOURCES test_scenario.cpp LIBS dm642_tb)
dm642_add_gtest(scenario_test_simple_scene SOURCES test_simple_scene.cpp LIBS dm642_tb)
dm642_add_gtest(scenario_test_simple_accuracy SOURCES test_simple_accuracy.cpp LIBS dm642_tb)
