# SystemC/TLM-2.0 models of the DM642 board, one folder per model (DESIGN.md 2).
# Each folder defines a static library dm642_model_<folder>; dm642_models links them all.
add_library(dm642_model_core STATIC
    core/clock.cpp
    core/register.cpp
    core/peripheral.cpp
    core/bus.cpp
    core/params.cpp
    core/platform_params.cpp
    core/memory.cpp
    core/huge_pages.cpp
    core/host_process.cpp
)
target_include_directories(dm642_model_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dm642_model_core PUBLIC dm642_systemc dm642_kernels yaml-cpp
                                              nlohmann_json::nlohmann_json)
dm642_target(dm642_model_core)

add_library(dm642_models INTERFACE)
target_link_libraries(dm642_models INTERFACE dm642_model_core)

# Model folders in dependency order; a folder joins the build once it has a CMakeLists.txt.
set(DM642_MODEL_FOLDERS sdram emif cache intc timer edma tvp5150 vport c64x dspbios board)
foreach(folder IN LISTS DM642_MODEL_FOLDERS)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
        add_subdirectory(${folder})
        target_link_libraries(dm642_models INTERFACE dm642_model_${folder})
    endif()
endforeach()
