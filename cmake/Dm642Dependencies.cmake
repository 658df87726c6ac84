# Every dependency is a Debian package (DESIGN.md section 7); tb/scripts/setup.sh installs them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc>=2.3.4)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# SystemC as a SYSTEM include so its headers never trip -Werror.
add_library(dm642_systemc INTERFACE)
target_include_directories(dm642_systemc SYSTEM INTERFACE ${SYSTEMC_INCLUDE_DIRS})
target_link_libraries(dm642_systemc INTERFACE PkgConfig::SYSTEMC Threads::Threads)
target_compile_definitions(dm642_systemc INTERFACE SC_INCLUDE_DYNAMIC_PROCESSES)

add_library(dm642_opencv INTERFACE)
target_include_directories(dm642_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(dm642_opencv INTERFACE ${OpenCV_LIBS})

add_library(dm642_cli11 INTERFACE)
target_link_libraries(dm642_cli11 INTERFACE CLI11::CLI11)

if(DM642_BUILD_TESTS)
    find_package(GTest REQUIRED)
endif()
if(DM642_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
endif()
