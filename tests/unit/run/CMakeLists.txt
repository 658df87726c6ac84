# dm642tb run's host-side speed figures (report.json host.speed), without a simulation.
dm642_add_gtest(run_test_host_speed SOURCES test_host_speed.cpp LIBS dm642_tb)
