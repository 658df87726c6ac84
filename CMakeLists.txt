cmake_minimum_required(VERSION 3.25)
project(dm642tb VERSION 0.1.0 LANGUAGES CXX)

# Debian's SystemC 2.3.4 is built for C++17; its API-version symbol
# (sc_api_version_2_3_4_cxx201703L) only links when we compile with the same standard.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DM642_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DM642_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DM642_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DM642_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(DM642_TEST_COMPILE_OPTIONS "" CACHE STRING
    "Extra compile options for the test code only (the asan preset: -O0)")
set(DM642_TB_COLD_COMPILE_OPTIONS "" CACHE STRING
    "Extra compile options for the testbench's set-up and reporting code (the asan preset: -O0)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(Dm642Warnings)
include(Dm642Linker)
include(Dm642Dependencies)

if(DM642_BUILD_TESTS)
    enable_testing()
    include(GoogleTest)
endif()

add_subdirectory(kernels)
add_subdirectory(models)
add_subdirectory(tb)
if(DM642_BUILD_TESTS)
    add_subdirectory(tests)
endif()
