# EDMA2 channel/transfer controller and QDMA of the DM642 (docs/models/edma.md).
add_library(dm642_model_edma STATIC
    edma.cpp
    param.cpp
)
target_link_libraries(dm642_model_edma PUBLIC dm642_model_core)
dm642_target(dm642_model_edma)
