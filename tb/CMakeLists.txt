# The testbench: firmware, scenario loader, checkers, reports and the dm642tb CLI.
# Subcommands live in tb/cli/cmd_<name>.cpp (registered in tb/cli/commands.cpp); main.cpp only
# dispatches. The rest of tb/ is the dm642_tb library and tb/cli (but main.cpp) dm642_tb_cli,
# so tests can link either.

# The scenario loader on its own as well, so the fuzz replay tests link it without the rest of
# the testbench (and without compiling it a second time).
file(GLOB DM642_TB_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
add_library(dm642_tb_scenario STATIC ${DM642_TB_SCENARIO_SOURCES})
target_include_directories(dm642_tb_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dm642_tb_scenario PUBLIC dm642_model_core dm642_model_tvp5150
                                               dm642_model_emif dm642_kernels)
dm642_target(dm642_tb_scenario)

file(GLOB DM642_TB_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/firmware/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/check/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/compare/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
add_library(dm642_tb STATIC ${DM642_TB_SOURCES})
target_include_directories(dm642_tb PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dm642_tb PUBLIC dm642_tb_scenario dm642_models dm642_kernels fmt::fmt)
dm642_target(dm642_tb)

# Set-up and reporting code (the CLI, scenario loading, compare, sweeps, the reports and the
# end-of-run checks) runs once per run; the simulation's hot path (firmware, run loop, trace
# recorder) is elsewhere. The asan preset compiles this code at -O0
# (DM642_TB_COLD_COMPILE_OPTIONS): at -O1 it took about a quarter of that build (377 of
# 1 529 CPU-s), for no run time that matters.
if(DM642_TB_COLD_COMPILE_OPTIONS)
    set(dm642_tb_cold_sources ${DM642_TB_SOURCES} ${DM642_TB_SCENARIO_SOURCES}
                              ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
    list(FILTER dm642_tb_cold_sources INCLUDE REGEX
         "/tb/(cli|scenario|compare|sweep)/|/tb/run/(report|figures|checks)\\.cpp$")
    set_source_files_properties(${dm642_tb_cold_sources} PROPERTIES
        COMPILE_OPTIONS "${DM642_TB_COLD_COMPILE_OPTIONS}")
endif()

# The subcommands (tb/cli, but main.cpp): every file that registers options includes CLI11,
# whose header alone costs ~4 s of compile time per file (it defines its validator objects in
# each). Compiled as one unity file, tb/cli pays that once instead of eleven times. CMake
# leaves a file with its own COMPILE_OPTIONS out of a unity file, so the cold options are the
# target's here.
file(GLOB DM642_TB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM DM642_TB_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(dm642_tb_cli STATIC ${DM642_TB_CLI_SOURCES})
target_link_libraries(dm642_tb_cli PUBLIC dm642_tb dm642_cli11)
set_target_properties(dm642_tb_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
if(DM642_TB_COLD_COMPILE_OPTIONS)
    target_compile_options(dm642_tb_cli PRIVATE ${DM642_TB_COLD_COMPILE_OPTIONS})
endif()
dm642_target(dm642_tb_cli)

add_executable(dm642tb cli/main.cpp)
target_link_libraries(dm642tb PRIVATE dm642_tb_cli)
dm642_target(dm642tb)
