# dm642tb run without a simulation: host-side speed figures (report.json host.speed) and the
# checks as pure functions of what a run observed, the report's FIFO-fill log, and report.json
# written a frame at a time.
dm642_add_gtest(run_test_host_speed SOURCES test_host_speed.cpp LIBS dm642_tb)
dm642_add_gtest(run_test_checks SOURCES test_checks.cpp LIBS dm642_tb)
dm642_add_gtest(run_test_fifo_fill_log SOURCES test_fifo_fill_log.cpp LIBS dm642_tb)
dm642_add_gtest(run_test_report_json SOURCES test_report_json.cpp LIBS dm642_tb)
