# dm642tb sweep without simulations: grid parsing and validation, designs, shards, manifest,
# results.csv / summary.md / sensitivity from synthetic point records, how points are launched.
dm642_add_gtest(sweep_test_design SOURCES test_sweep_design.cpp LIBS dm642_tb)
dm642_add_gtest(sweep_test_results SOURCES test_sweep_results.cpp LIBS dm642_tb)
dm642_add_gtest(sweep_test_launch SOURCES test_sweep_launch.cpp LIBS dm642_tb_cli)
