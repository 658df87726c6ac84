# Google Benchmark programs: built with the project, run by hand or by docs/performance.md's
# commands, never by ctest (speed is not a test).
if(DM642_BUILD_BENCHMARKS)
    file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
    foreach(source IN LISTS bench_sources)
        get_filename_component(name ${source} NAME_WE)
        add_executable(${name} ${source})
        target_link_libraries(${name} PRIVATE dm642_tb benchmark::benchmark)
        target_compile_definitions(${name} PRIVATE DM642_TEST_DATA="${DM642_TEST_DATA}")
        dm642_target(${name})
    endforeach()
endif()
