// The ranging kernels' cycle model: the frame's workload drives the cost.
#include <gtest/gtest.h>

#include <stdexcept>

#include "models/c64x/ranging_costs.h"

namespace dm642 {
namespace {

PipelineWorkload paper_workload(int64_t searches) {
    PipelineWorkload w;
    w.width = 360;
    w.height = 288;
    w.gauss_taps = 5;
    w.window = 15;
    w.disparities = 49;
    w.feature_pixels = searches;
    w.left_searches = searches;
    w.left_matches = searches;
    w.confidence_regions = 24 * 20;
    w.valid_after_confidence = searches;
    w.right_searches = searches;
    w.valid_after_lr = searches;
    return w;
}

TEST(RangingCosts, MatchingCostIsLinearInTheSearches) {
    const PipelineParams p;
    const CostParams c;
    auto cpu = [&](int64_t s) {
        return predict_ranging_cost(paper_workload(s), p, c).find("match_left")->cost.cpu_cycles;
    };
    EXPECT_EQ(cpu(3000) - cpu(2000), cpu(2000) - cpu(1000));
    EXPECT_GT(cpu(1000), cpu(1));
}

TEST(RangingCosts, SadDisparityLoopIsResourceBound) {
    // 15x15 window, rows as 4 words: 60 LDNDW, 60 SUBABS4, 60 DOTPU4, 59 ADD tree, running
    // minimum, cost store, pointer, BDEC: 186 ops on .L/.S/.D -> 31 cycles per disparity.
    const auto r = predict_ranging_cost(paper_workload(100), PipelineParams{}, CostParams{});
    const RangingKernelCost* m = r.find("match_left");
    ASSERT_NE(m, nullptr);
    ASSERT_FALSE(m->cost.loops.empty());
    EXPECT_EQ(m->cost.loops[0].name, "disparities");
    EXPECT_EQ(m->cost.loops[0].ii, 31);
    EXPECT_EQ(m->cost.loops[0].trips, 49);
    EXPECT_EQ(m->cost.loops[0].outer_trips, 100);
}

TEST(RangingCosts, PixelKernelsDoNotDependOnFeatures) {
    const PipelineParams p;
    const CostParams c;
    const auto a = predict_ranging_cost(paper_workload(100), p, c);
    const auto b = predict_ranging_cost(paper_workload(10000), p, c);
    for (const char* name : {"gaussian", "prefilter", "sobel"}) {
        EXPECT_EQ(a.find(name)->cost.cpu_cycles, b.find(name)->cost.cpu_cycles) << name;
    }
    EXPECT_LT(a.total_cycles(), b.total_cycles());
}

TEST(RangingCosts, GaussianFollowsTheTaps) {
    PipelineWorkload w = paper_workload(0);
    const PipelineParams p;
    const CostParams c;
    const int64_t five = predict_ranging_cost(w, p, c).find("gaussian")->cost.cpu_cycles;
    w.gauss_taps = 9;
    EXPECT_GT(predict_ranging_cost(w, p, c).find("gaussian")->cost.cpu_cycles, five);
    w.gauss_taps = 4;
    EXPECT_THROW(predict_ranging_cost(w, p, c), std::invalid_argument);
}

TEST(RangingCosts, FramesInL2SramHaveNoSdramMisses) {
    CostParams c;
    c.frame_in_l2sram = true;
    const auto r = predict_ranging_cost(paper_workload(5000), PipelineParams{}, c);
    for (const auto& k : r.kernels)
        EXPECT_EQ(k.cost.mem.l2_misses, 0) << k.name;
    const auto ext = predict_ranging_cost(paper_workload(5000), PipelineParams{}, CostParams{});
    EXPECT_LT(r.stall_cycles(), ext.stall_cycles());
    EXPECT_EQ(r.cpu_cycles(), ext.cpu_cycles());
}

TEST(RangingCosts, DisabledStagesAreNotCharged) {
    PipelineParams p;
    p.confidence_threshold = -1;
    p.lr_max_diff = -1;
    const auto r = predict_ranging_cost(paper_workload(1000), p, CostParams{});
    EXPECT_EQ(r.find("confidence"), nullptr);
    EXPECT_EQ(r.find("match_right"), nullptr);
    EXPECT_NE(r.find("match_left"), nullptr);
}

TEST(RangingCosts, BadWorkloadIsRejected) {
    PipelineWorkload w = paper_workload(10);
    w.left_searches = -1;
    EXPECT_THROW(predict_ranging_cost(w, PipelineParams{}, CostParams{}), std::invalid_argument);
    w = paper_workload(10);
    w.width = 0;
    EXPECT_THROW(predict_ranging_cost(w, PipelineParams{}, CostParams{}), std::invalid_argument);
}

TEST(RangingCosts, SyntheticWorkloadUsesThePaperParameters) {
    const PipelineParams p;
    const PipelineWorkload w = synthetic_workload(p, 360, 288, 0.1);
    EXPECT_EQ(w.disparities, 49);
    EXPECT_EQ(w.window, 15);
    EXPECT_EQ(w.feature_pixels, 10368);
    EXPECT_EQ(w.confidence_regions, 24 * 20);
    EXPECT_THROW(synthetic_workload(p, 360, 288, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

int64_t match_total(const PipelineWorkload& w, SadMethod method) {
    CostParams c;
    c.sad_method = method;
    return predict_ranging_cost(w, PipelineParams{}, c).find("match_left")->cost.total_cycles();
}

TEST(RangingCosts, RunningSumsCostTheSameWhateverTheFeatures) {
    CostParams c;
    c.sad_method = SadMethod::kRunning;
    auto row_update = [&](int64_t searches) {
        const auto r = predict_ranging_cost(paper_workload(searches), PipelineParams{}, c);
        const auto& loops = r.find("match_left")->cost.loops;
        EXPECT_EQ(loops.at(1).name, "row_update");
        return loops.at(1).cycles;
    };
    EXPECT_EQ(row_update(10), row_update(50000));
    EXPECT_GT(row_update(10), 0);
}

TEST(RangingCosts, AutoTakesTheCheaperMethod) {
    for (int64_t searches : {100, 5000, 60000}) {
        const PipelineWorkload w = paper_workload(searches);
        const int64_t direct = match_total(w, SadMethod::kDirect);
        const int64_t running = match_total(w, SadMethod::kRunning);
        EXPECT_EQ(match_total(w, SadMethod::kAuto), std::min(direct, running)) << searches;
    }
    // Sparse features favour the direct form, dense ones the running sums.
    EXPECT_LT(match_total(paper_workload(100), SadMethod::kDirect),
              match_total(paper_workload(100), SadMethod::kRunning));
    EXPECT_GT(match_total(paper_workload(60000), SadMethod::kDirect),
              match_total(paper_workload(60000), SadMethod::kRunning));
}

}  // namespace
}  // namespace dm642
