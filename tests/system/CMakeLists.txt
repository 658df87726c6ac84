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
# bad_inputs/: the bad-input corpus through the CLI (run, range, calibrate, costmodel): each
# case exits 2 with a one-line error naming the file and field, and writes nothing.
dm642_add_system_test(system_bad_inputs SOURCES bad_inputs/test_bad_inputs.cpp)
# signals/: SIGINT and SIGTERM during `dm642tb run`: complete reports marked interrupted, exit 1.
dm642_add_system_test(system_signals SOURCES signals/test_signals.cpp)
# soak/: 2,000 frames of traces/default with flat memory. Minutes long, so it carries the label
# "soak", which the release and asan test presets exclude: `ctest --preset soak` runs it.
add_executable(system_soak soak/test_soak.cpp)
target_link_libraries(system_soak PRIVATE dm642_test_main)
add_dependencies(system_soak dm642tb)
# Per frame, the reports keep one frames[] entry and the timeline's spans and samples; the
# allowance (KiB per frame) is below one captured 360x288 field, so a leaked image per frame
# fails (docs/reliability.md).
target_compile_definitions(system_soak PRIVATE DM642_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DM642TB_BINARY="$<TARGET_FILE:dm642tb>" DM642_SYSTEM_OUT="${CMAKE_CURRENT_BINARY_DIR}/system_soak_out"
    SOAK_KB_PER_FRAME=64)
dm642_target(system_soak)
gtest_discover_tests(system_soak DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3600 LABELS soak)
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
