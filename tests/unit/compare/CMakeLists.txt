# dm642tb compare's rules on reports built in memory (no simulation), and its JUnit XML read
# back by libxml2 (a real parser, so "well formed" is not our own opinion).
pkg_check_modules(DM642_LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
dm642_add_gtest(compare_test_compare SOURCES test_compare.cpp LIBS dm642_tb PkgConfig::DM642_LIBXML2)
