# Google Benchmark programs: built with the project, run by hand or by docs/performance.md's
# commands, never by ctest (speed is not a test).
if(DM642_BUILD_BENCHMARKS)
    file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
    foreach(source IN LISTS bench_sources)
        get_filename_component(name ${source} NAME_WE)
        add_executable(${name} ${source})
        if(name MATCHES "^bench_sc_")
            # bench_sc_*: SystemC itself, no model (its sc_main runs the benchmarks).
            target_link_libraries(${name} PRIVATE dm642_systemc benchmark::benchmark)
        else()
            # The kernels only: these never enter SystemC (and have no sc_main for it).
            target_link_libraries(${name} PRIVATE dm642_kernels benchmark::benchmark)
        endif()
        target_compile_definitions(${name} PRIVATE DM642_TEST_DATA="${DM642_TEST_DATA}")
        dm642_target(${name})
    endforeach()
endif()

# The speed guard that does not flake: callgrind's instruction count of one fixed pipeline run
# (guard_pipeline) against a committed reference, with the tolerance documented in
# docs/performance.md "Speed guard". Instructions, not time: the same binary and inputs give
# the same count whatever else the machine runs. Skipped (exit 77) where valgrind is absent.
add_executable(guard_pipeline guard_pipeline.cpp)
target_link_libraries(guard_pipeline PRIVATE dm642_kernels)
target_compile_definitions(guard_pipeline PRIVATE DM642_TEST_DATA="${DM642_TEST_DATA}")
dm642_target(guard_pipeline)
# The reference counts are those of the Release build; a sanitized or Debug build runs other
# instructions, so there the guard is not registered.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT DM642_SANITIZE)
    set(guard ${CMAKE_CURRENT_SOURCE_DIR}/callgrind_guard.sh)
    set(reference ${CMAKE_CURRENT_SOURCE_DIR}/guard_reference.txt)
    add_test(NAME speed.callgrind_pipeline
             COMMAND ${guard} ${reference} tsukuba *measured_run* $<TARGET_FILE:guard_pipeline> 0
                     -- $<TARGET_FILE:guard_pipeline> tsukuba pipeline)
    # The portable SSE2 path too, which CPUs with AVX2 never take by themselves.
    add_test(NAME speed.callgrind_pipeline_portable
             COMMAND ${guard} ${reference} tsukuba-portable *measured_run*
                     $<TARGET_FILE:guard_pipeline> 0 -- $<TARGET_FILE:guard_pipeline> tsukuba
                     portable)
    # The whole platform: four frames of traces/default (three ranged), everything inside
    # sc_start (cameras, video ports, EDMA, EMIF, SDRAM, firmware, kernels, the scheduler).
    # Exit 1: the default scenario's verdict is FAIL (63 ms frames against the 39 ms budget).
    add_test(NAME speed.callgrind_platform
             COMMAND ${guard} ${reference} platform-default sc_core::sc_start*
                     $<TARGET_FILE:guard_pipeline> 1 -- $<TARGET_FILE:dm642tb> run
                     ${PROJECT_SOURCE_DIR}/traces/default/scenario.yaml --set run.trace=false
                     --set run.frames=4 --out @WORK@)
    # The same at run.fidelity=field, the level sweeps use for speed: its platform share is
    # smaller, so a regression in the capture path shows more plainly here.
    add_test(NAME speed.callgrind_platform_field
             COMMAND ${guard} ${reference} platform-field sc_core::sc_start*
                     $<TARGET_FILE:guard_pipeline> 1 -- $<TARGET_FILE:dm642tb> run
                     ${PROJECT_SOURCE_DIR}/traces/default/scenario.yaml --set run.trace=false
                     --set run.frames=4 --set run.fidelity=field --out @WORK@)
    set_tests_properties(speed.callgrind_pipeline speed.callgrind_pipeline_portable
                         speed.callgrind_platform speed.callgrind_platform_field
                         PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
