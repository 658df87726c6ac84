#The board : builds every model from a Config, maps them on the Bus(address_map.h) and wires
#the event lines.Links every other model library so a testbench needs only this one.
add_library(dm642_model_board STATIC board.cpp capture_plan.cpp fault_injector.cpp)
    target_link_libraries(
        dm642_model_board PUBLIC dm642_model_core dm642_model_sdram dm642_model_emif
            dm642_model_cache dm642_model_intc dm642_model_timer dm642_model_edma
                dm642_model_tvp5150 dm642_model_vport dm642_model_c64x dm642_model_dspbios)
        dm642_target(dm642_model_board)
