// CostParams from the platform parameters: the table's defaults are the model's defaults, and
// --set reaches the model.
#include <gtest/gtest.h>

#include "models/c64x/cost_config.h"

namespace dm642 {
namespace {

TEST(CostConfig, TableDefaultsAreTheModelDefaults) {
    const CostParams from_table = cost_params_from_config(Config{});
    const CostParams built_in;
    EXPECT_EQ(from_table.call_overhead_cycles, built_in.call_overhead_cycles);
    EXPECT_EQ(from_table.branch_latency, built_in.branch_latency);
    EXPECT_EQ(from_table.l1d_miss_cycles, built_in.l1d_miss_cycles);
    EXPECT_EQ(from_table.l2_miss_overhead_cycles, built_in.l2_miss_overhead_cycles);
    EXPECT_EQ(from_table.effective_l2_miss_cycles(), built_in.effective_l2_miss_cycles());
    EXPECT_EQ(from_table.l2_cache_bytes, built_in.l2_cache_bytes);
    EXPECT_EQ(from_table.frame_in_l2sram, built_in.frame_in_l2sram);
    EXPECT_EQ(from_table.sad_method, built_in.sad_method);
}

TEST(CostConfig, OverridesReachTheModel) {
    Config config;
    config.set_assignment("emif.clock_mhz=100");
    config.set_assignment("c64x.sad_method=direct");
    config.set_assignment("l2.cache_kb=0");
    const CostParams p = cost_params_from_config(config);
    // (2 + 3 + 16) ECLK at 100 MHz = 126 CPU cycles, + 8 controller overhead
    EXPECT_EQ(p.effective_l2_miss_cycles(), 126 + 8);
    EXPECT_EQ(p.sad_method, SadMethod::kDirect);
    EXPECT_EQ(p.l2_cache_bytes, 0);
    config.set_assignment("c64x.l2_miss_cycles=250");
    EXPECT_EQ(cost_params_from_config(config).effective_l2_miss_cycles(), 250);
}

}  // namespace
}  // namespace dm642
