// The run's budget check (tb/run/checks.h): what decides dm642tb run's exit code for frame time.
#include <gtest/gtest.h>

#include <algorithm>

#include "tb/run/checks.h"

namespace dm642 {
namespace {

const CheckResult& budget_of(const std::vector<CheckResult>& checks) {
    const auto it = std::find_if(checks.begin(), checks.end(),
                                 [](const CheckResult& c) { return c.name == "budget"; });
    EXPECT_NE(it, checks.end());
    return *it;
}

RunObservations with_frames(std::initializer_list<double> ranging_ms) {
    RunObservations obs;
    obs.budget_ms = 39.0;
    uint64_t index = 0;
    for (double ms : ranging_ms) {
        FrameResult f;
        f.index = index++;
        f.ranging_ms = ms;
        obs.frames.push_back(f);
    }
    return obs;
}

TEST(BudgetCheck, PassesWhenEveryFrameIsWithinTheBudget) {
    const std::vector<CheckResult> checks = run_checks(with_frames({12.0, 39.0}));
    const CheckResult& budget = budget_of(checks);
    EXPECT_TRUE(budget.pass);
    EXPECT_TRUE(budget.failures.empty());
    EXPECT_EQ(budget.detail, "0 of 2 frames over the 39.000 ms budget");
}

TEST(BudgetCheck, NamesEachFrameOverTheBudget) {
    const std::vector<CheckResult> checks = run_checks(with_frames({12.0, 39.5, 63.6}));
    const CheckResult& budget = budget_of(checks);
    EXPECT_FALSE(budget.pass);
    ASSERT_EQ(budget.failures.size(), 2u);
    EXPECT_NE(budget.failures[0].find("firmware frame 1 took 39.500 ms"), std::string::npos);
    EXPECT_NE(budget.failures[1].find("firmware frame 2 took 63.600 ms"), std::string::npos);
}

TEST(BudgetCheck, ARunThatRangedNoFrameFails) {
    // Every pair dropped (or the firmware never finished one): no frame is within the budget,
    // and a dead system must not exit 0.
    const std::vector<CheckResult> checks = run_checks(with_frames({}));
    const CheckResult& budget = budget_of(checks);
    EXPECT_FALSE(budget.pass);
    EXPECT_TRUE(budget.evaluated);
    ASSERT_EQ(budget.failures.size(), 1u);
    EXPECT_EQ(budget.failures[0], "budget: the firmware ranged no frame in the run");
}

}  // namespace
}  // namespace dm642
