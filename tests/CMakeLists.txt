# Tiers of DESIGN.md 6: unit/ (no sc_start), models/ (one bench per executable, sc_start once),
# system/ (the dm642tb binary on scenarios). gtest_discover_tests runs every TEST in its own
# process, so no test sees another's SystemC kernel state.
set(DM642_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_library(dm642_test_main STATIC support/systemc_test_main.cpp)
target_link_libraries(dm642_test_main PUBLIC dm642_systemc GTest::gtest GTest::gmock)
target_include_directories(dm642_test_main PUBLIC ${PROJECT_SOURCE_DIR})
dm642_target(dm642_test_main)
# The presets compile the test code itself at -O0 (DM642_TEST_COMPILE_OPTIONS): optimising
# gtest's and nlohmann/json's expansions (and instrumenting them, under the sanitizers) costs
# more build time than the tests take to run, and build time decides what fits in CI
# (docs/reliability.md "Sanitizers"). The models, kernels and testbench under test keep the
# preset's optimisation.
target_compile_options(dm642_test_main PUBLIC ${DM642_TEST_COMPILE_OPTIONS})

# dm642_add_gtest(NAME SOURCES a.cpp b.cpp LIBS lib... [TIMEOUT s])
function(dm642_add_gtest name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 60)
    endif()
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE dm642_test_main ${ARG_LIBS})
    target_compile_definitions(${name} PRIVATE DM642_TEST_DATA="${DM642_TEST_DATA}"
                                               DM642_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    dm642_target(${name})
    # The unit tier (tests/unit) carries the label "unit" and joins the target unit_tests, the
    # model tier (tests/models) the label "models" and the target model_tests, so those two
    # build and run without the system tier (tb/scripts/asan.sh models).
    if(CMAKE_CURRENT_SOURCE_DIR MATCHES "/tests/unit/")
        set_property(GLOBAL APPEND PROPERTY DM642_UNIT_TEST_TARGETS ${name})
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                             PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS unit)
    elseif(CMAKE_CURRENT_SOURCE_DIR MATCHES "/tests/models/")
        set_property(GLOBAL APPEND PROPERTY DM642_MODEL_TEST_TARGETS ${name})
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                             PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS models)
    else()
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
    endif()
endfunction()

# Each folder owns its CMakeLists.txt; a folder joins once it has one:
# unit/<area>/, models/<model>/, system/, bench/ (benchmarks: built, not run by ctest).
file(GLOB test_folders LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/models/*)
list(APPEND test_folders ${CMAKE_CURRENT_SOURCE_DIR}/system ${CMAKE_CURRENT_SOURCE_DIR}/bench)
foreach(folder IN LISTS test_folders)
    if(EXISTS ${folder}/CMakeLists.txt)
        add_subdirectory(${folder})
    endif()
endforeach()
get_property(dm642_unit_test_targets GLOBAL PROPERTY DM642_UNIT_TEST_TARGETS)
add_custom_target(unit_tests)
add_dependencies(unit_tests ${dm642_unit_test_targets})
get_property(dm642_model_test_targets GLOBAL PROPERTY DM642_MODEL_TEST_TARGETS)
add_custom_target(model_tests)
add_dependencies(model_tests ${dm642_model_test_targets})

# Repository hygiene: every C++ file is formatted, and docs/parameters.md matches the code.
add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/tb/scripts/check-format.sh)
add_test(NAME docs.parameters_page
         COMMAND ${PROJECT_SOURCE_DIR}/tb/scripts/parameters-doc.sh $<TARGET_FILE:dm642tb> --check)
