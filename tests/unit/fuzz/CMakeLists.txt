# Fuzz targets (docs/reliability.md). Each target's LLVMFuzzerTestOneInput is built twice:
#  - with -DDM642_FUZZ=ON and clang (tb/scripts/fuzz.sh): a libFuzzer executable fuzz_<name>;
#  - always: fuzz_replay_<name>, a GoogleTest that feeds it corpus/<name>/* and
#    regressions/<name>/* (every crash a fuzzer found), so findings stay fixed in ctest.
set(DM642_FUZZ_SOURCES
    calibration_yaml ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_calibration_yaml.cpp
    middlebury_calib ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_middlebury_calib.cpp
    scenario ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_scenario.cpp
    traffic_csv ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_traffic_csv.cpp
    bt656 ${PROJECT_SOURCE_DIR}/tests/unit/video/fuzz_bt656.cpp)
set(DM642_FUZZ_LIBS_calibration_yaml dm642_kernels)
set(DM642_FUZZ_LIBS_middlebury_calib dm642_kernels)
# The scenario loader's library rather than all of dm642_tb, so a fuzz build compiles only
# what the parsers use.
set(DM642_FUZZ_LIBS_scenario dm642_tb_scenario)
set(DM642_FUZZ_LIBS_traffic_csv dm642_tb_scenario)
set(DM642_FUZZ_LIBS_bt656 dm642_bt656)

list(LENGTH DM642_FUZZ_SOURCES n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET DM642_FUZZ_SOURCES ${i} name)
    list(GET DM642_FUZZ_SOURCES ${j} source)
    dm642_add_gtest(fuzz_replay_${name} SOURCES fuzz_replay.cpp ${source}
                    LIBS ${DM642_FUZZ_LIBS_${name}})
    target_compile_definitions(fuzz_replay_${name} PRIVATE DM642_FUZZ_TARGET="${name}"
        DM642_FUZZ_SUITE=FuzzReplay_${name}
        DM642_FUZZ_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch_${name}")
    # tests/unit/video defines fuzz_bt656 itself.
    if(DM642_FUZZ AND NOT name STREQUAL "bt656")
        add_executable(fuzz_${name} ${source})
        target_link_libraries(fuzz_${name} PRIVATE ${DM642_FUZZ_LIBS_${name}})
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        dm642_target(fuzz_${name})
    endif()
endforeach()
