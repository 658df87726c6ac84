// CostParams from the platform configuration (models/core/params.h). Header-only so that
// dm642_c64x_cost itself stays free of the SystemC-linked parameter layer; include it only in
// targets that link dm642_model_core (the CLI, the core model).
#pragma once

#include "models/c64x/cost_model.h"
#include "models/core/params.h"

#include <string>

namespace dm642 {

inline CostParams cost_params_from_config(const Config& config) {
    CostParams p;
    p.call_overhead_cycles = static_cast<int>(config.get_int("c64x.call_overhead_cycles"));
    p.branch_latency = static_cast<int>(config.get_int("c64x.branch_cycles"));
    p.l1d_miss_cycles = static_cast<int>(config.get_int("l1d.miss_cycles"));
    p.l2_miss_cycles = config.get_int("c64x.l2_miss_cycles");
    p.l2_miss_overhead_cycles = static_cast<int>(config.get_int("l2.miss_overhead_cycles"));
    p.emif.cpu_mhz = config.get_double("cpu.clock_mhz");
    p.emif.emif_mhz = config.get_double("emif.clock_mhz");
    p.emif.width_bits = static_cast<int>(config.get_int("emif.width_bits"));
    p.emif.trcd = static_cast<int>(config.get_int("sdram.trcd"));
    p.emif.cas_latency = static_cast<int>(config.get_int("sdram.cas_latency"));
    p.l2_cache_bytes = config.get_int("l2.cache_kb") * 1024;
    p.frame_in_l2sram = config.get_bool("c64x.frame_in_l2sram");
    const std::string method = config.get_string("c64x.sad_method");
    p.sad_method = method == "direct"    ? SadMethod::kDirect
                   : method == "running" ? SadMethod::kRunning
                                         : SadMethod::kAuto;
    return p;
}

}  // namespace dm642
