# System tests: the dm642tb binary run end to end, outputs checked against golden expectations.
# One entry per scenario folder below; each adds its own executable(s). Drivers get the binary
# via DM642TB_BINARY (a generator expression, so it is always the binary of this build) and a
# scratch directory inside the build tree via DM642_SYSTEM_OUT.
#
# dm642_add_system_test(NAME SOURCES a.cpp ... [LIBS lib...] [TIMEOUT s])
function(dm642_add_system_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 120)
    endif()
    dm642_add_gtest(${name} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS} TIMEOUT ${ARG_TIMEOUT})
    add_dependencies(${name} dm642tb)
    target_compile_definitions(${name} PRIVATE
        DM642TB_BINARY="$<TARGET_FILE:dm642tb>"
        DM642_SYSTEM_OUT="${CMAKE_CURRENT_BINARY_DIR}/${name}_out")
endfunction()

# --- scenario list (add new ones below) -----------------------------------------------------
# range/: `dm642tb range` on Middlebury tsukuba (vs ground truth), on a rendered plane with a
# Middlebury-style calib.txt (distance vs truth), bad inputs (exit 2); `dm642tb calibrate` on
# the OpenCV chessboard pairs.
dm642_add_system_test(system_range SOURCES range/test_range_cli.cpp LIBS dm642_kernels)
# run/: `dm642tb run` on the default trace (4 frames): exit code vs checks, report keys, frames.csv,
# byte-identical repeat outside "host", bad --set and missing scenario (exit 2).
dm642_add_system_test(system_run SOURCES run/test_run_cli.cpp)
# run/test_run_report.cpp: report.md's plots, Fig. 9 images, Table 2 (traces/simple) and Table 3,
# the disparity accuracy, byte-identical figures across two runs, a run without gnuplot.
dm642_add_system_test(system_run_report SOURCES run/test_run_report.cpp
    LIBS dm642_kernels fmt::fmt TIMEOUT 300)
# run/test_run_faults.cpp: every fault type injected (exit 1, FAIL lines with component and
# time, report.json faults) and traces/bt656 raw captures ranging as their source pictures.
dm642_add_system_test(system_run_faults SOURCES run/test_run_faults.cpp TIMEOUT 300)
# sweep/: `dm642tb sweep` / `sweep-merge` on the default trace (2 frames, 2x2 grid): shards
# merged equal the whole sweep, resume, interruption, bad arguments (exit 2).
dm642_add_system_test(system_sweep SOURCES sweep/test_sweep_cli.cpp TIMEOUT 600)
add_test(NAME system_sweep.cluster_scripts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_scripts.sh $<TARGET_FILE:dm642tb>
                 ${CMAKE_CURRENT_BINARY_DIR}/system_sweep_scripts_out)
set_tests_properties(system_sweep.cluster_scripts PROPERTIES TIMEOUT 600)
# compare/: `dm642tb compare` on a real regression (default trace, 4 frames, 500 vs 600 MHz),
# bad inputs (exit 2); and every shipped trace run in full against traces/<name>/baseline.json.
dm642_add_system_test(system_compare SOURCES compare/test_compare_cli.cpp)
dm642_add_system_test(system_baselines SOURCES compare/test_baselines.cpp TIMEOUT 300)
