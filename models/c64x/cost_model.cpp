// C64x cycle cost model: see cost_model.h (issue 4).
