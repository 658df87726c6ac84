// The run's checks (tb/run/checks.h): what decides dm642tb run's exit code, and how much they list.
#include <gtest/gtest.h>

#include <fmt/format.h>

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

TEST(BudgetCheck, ListsTheFirstFramesOverTheBudgetAndCountsTheRest) {
    std::vector<double> ms(kMaxFailureLines + 7, 63.0);
    ms[2] = 12.0;  // within the budget: neither listed nor counted
    RunObservations obs = with_frames({});
    for (size_t i = 0; i < ms.size(); ++i) {
        FrameResult f;
        f.index = i;
        f.ranging_ms = ms[i];
        obs.frames.push_back(f);
    }
    const std::vector<CheckResult> checks = run_checks(obs);
    const CheckResult& budget = budget_of(checks);
    EXPECT_FALSE(budget.pass);
    ASSERT_EQ(budget.failures.size(), kMaxFailureLines + 1);
    EXPECT_NE(budget.failures[2].find("firmware frame 3 took"), std::string::npos);
    EXPECT_NE(budget.failures[kMaxFailureLines - 1].find(
                  fmt::format("firmware frame {} took", kMaxFailureLines)),
              std::string::npos);
    EXPECT_EQ(budget.failures.back(), "budget: 6 more frames over the budget not listed");
    EXPECT_EQ(budget.detail, fmt::format("{} of {} frames over the 39.000 ms budget",
                                         kMaxFailureLines + 6, kMaxFailureLines + 7));
}

const CheckResult& check_named(const std::vector<CheckResult>& checks, const std::string& name) {
    const auto it = std::find_if(checks.begin(), checks.end(),
                                 [&name](const CheckResult& c) { return c.name == name; });
    EXPECT_NE(it, checks.end());
    return *it;
}

TEST(RaceCheck, ListsExactlyTheCapWithoutAClosingLine) {
    RunObservations obs = with_frames({12.0});
    obs.races.resize(kMaxFailureLines);
    obs.race_count = kMaxFailureLines;
    const std::vector<CheckResult> checks = run_checks(obs);
    const CheckResult& races = check_named(checks, "buffer_races");
    EXPECT_FALSE(races.pass);
    EXPECT_EQ(races.failures.size(), kMaxFailureLines);
    EXPECT_EQ(races.failures.back().find("more"), std::string::npos);
}

TEST(RaceCheck, CountsTheRacesBeyondTheCapInOneLine) {
    RunObservations obs = with_frames({12.0});
    obs.races.resize(kMaxFailureLines + 1000);
    obs.race_count = kMaxFailureLines + 1000;
    obs.races.front() = {1, 2, 17, sc_core::sc_time(281.5, sc_core::SC_MS)};
    const std::vector<CheckResult> checks = run_checks(obs);
    const CheckResult& races = check_named(checks, "buffer_races");
    ASSERT_EQ(races.failures.size(), kMaxFailureLines + 1);
    EXPECT_EQ(races.failures.front(),
              "buffer_races: EDMA channel 17 wrote camera 1 buffer 2 while the task owned it, at "
              "281.500000 ms");
    EXPECT_EQ(races.failures.back(), "buffer_races: 1000 more races not listed");
    EXPECT_EQ(races.detail, fmt::format("{} buffer races (allowed 0)", kMaxFailureLines + 1000));
}

TEST(RaceCheck, CountsTheRacesTheFirmwareKeptOnlyAsACount) {
    RunObservations obs = with_frames({12.0});
    obs.races.resize(kMaxFailureLines + 10);  // the records kept in full
    obs.race_count = 5000;
    const std::vector<CheckResult> checks = run_checks(obs);
    const CheckResult& races = check_named(checks, "buffer_races");
    EXPECT_FALSE(races.pass);
    ASSERT_EQ(races.failures.size(), kMaxFailureLines + 1);
    EXPECT_EQ(races.failures.back(),
              fmt::format("buffer_races: {} more races not listed", 5000 - kMaxFailureLines));
    EXPECT_EQ(races.detail, "5000 buffer races (allowed 0)");
}

TEST(DropCheck, KeepsTheTotalAfterTheListedGaps) {
    RunObservations obs = with_frames({});
    for (size_t i = 0; i < kMaxFailureLines + 2; ++i) {
        FrameResult f;
        f.index = i;
        f.ranging_ms = 12.0;
        f.dropped_before = 1;
        obs.frames.push_back(f);
    }
    obs.frames_dropped = kMaxFailureLines + 2;
    obs.max_drops = 0;
    const std::vector<CheckResult> checks = run_checks(obs);
    const CheckResult& drops = check_named(checks, "frames_dropped");
    ASSERT_EQ(drops.failures.size(), kMaxFailureLines + 2);
    EXPECT_EQ(drops.failures[kMaxFailureLines], "frames_dropped: 2 more gaps not listed");
    EXPECT_EQ(drops.failures.back(),
              fmt::format("frames_dropped: {} in total > 0 allowed", kMaxFailureLines + 2));
}

}  // namespace
}  // namespace dm642
