#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kernels/io.h"
#include "tb/sweep/sweep_design.h"
#include "tb/sweep/sweep_results.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

SweepSpec two_axes(SweepDesign design) {
    SweepSpec spec;
    spec.scenario_path = "s.yaml";
    spec.scenario_name = "synthetic";
    spec.design = design;
    spec.axes = {parse_grid("cpu.clock_mhz=500,600,720"), parse_grid("vp.fifo_bytes=1024,5120")};
    return spec;
}

// A completed record whose frame time falls with the clock and whose FIFO peak grows as the
// FIFO shrinks, as a stand-in for what the board reports.
PointRecord record(const SweepPoint& p, double frame_ms, int peak, int fifo_bytes, bool overrun) {
    PointRecord r;
    r.point = p;
    r.state = PointRecord::State::kCompleted;
    r.exit_code = frame_ms <= 39 && !overrun ? 0 : 1;
    r.config = {{"cpu.clock_mhz", 500.0}, {"vp.fifo_bytes", fifo_bytes}, {"algo.window", 15}};
    r.summary = {
        {"frames", 4},
        {"frame_time_ms", {{"mean", frame_ms - 0.5}, {"max", frame_ms}, {"p99", frame_ms}}},
        {"budget_ms", 39.0},
        {"budget_pass", frame_ms <= 39},
        {"fifo_overruns", overrun ? 2 : 0},
        {"max_fifo_fill_bytes", peak},
        {"frames_dropped", 0},
        {"buffer_races", 0},
        {"range_error_pct", nullptr},
        {"cpu_load", 0.9},
        {"emif_utilization", 0.1}};
    r.host = {{"wall_s", 1.25}, {"process_wall_s", 1.5}};
    return r;
}

std::vector<PointRecord> synthetic(const SweepSpec& spec) {
    const double clock_ms[] = {60, 50, 40};
    const int fifo[] = {1024, 5120};
    std::vector<PointRecord> records;
    for (const SweepPoint& p : generate_points(spec)) {
        const bool small = p.levels[1] == 0;
        records.push_back(record(p, clock_ms[p.levels[0]] + (small ? 1 : 0), small ? 512 : 400,
                                 fifo[p.levels[1]], small && p.levels[0] == 0));
    }
    return records;
}

TEST(SweepResults, CsvHasOneRowPerPointEveryKpiAndEveryParameter) {
    const SweepSpec spec = two_axes(SweepDesign::kFull);
    std::vector<PointRecord> records = synthetic(spec);
    records[5].state = PointRecord::State::kNotRun;
    const std::string csv = make_results_csv(spec, records);
    std::istringstream lines(csv);
    std::string header;
    std::getline(lines, header);
    EXPECT_EQ(header,
              "point,exit_code,cpu.clock_mhz,vp.fifo_bytes,budget_ms,budget_pass,buffer_races,"
              "cpu_load,emif_utilization,fifo_overruns,frame_time_ms.max,frame_time_ms.mean,"
              "frame_time_ms.p99,frames,frames_dropped,max_fifo_fill_bytes,range_error_pct,"
              "budget_margin_ms,fifo_margin_bytes,algo.window");
    std::string row;
    std::getline(lines, row);
    EXPECT_EQ(row, "p0000,1,500,1024,39,false,0,0.9,0.1,2,61,60.5,61,4,0,512,,-22,0,15");
    size_t rows = 1;
    while (std::getline(lines, row))
        ++rows;
    EXPECT_EQ(rows, 5u);  // the point that did not run has no row
    EXPECT_EQ(csv.find("1.25"), std::string::npos) << "host timings stay out of results.csv";
    EXPECT_NE(make_host_csv(records).find("p0000,1,1.5,1.25"), std::string::npos);
}

TEST(SweepResults, SensitivityRanksTheLargestMainEffectFirst) {
    const SweepSpec spec = two_axes(SweepDesign::kFull);
    const std::vector<PointRecord> records = synthetic(spec);
    const auto by_time = rank_sensitivity(spec, records, frame_time_ms);
    ASSERT_EQ(by_time.size(), 2u);
    EXPECT_EQ(by_time[0].axis, 0u);
    EXPECT_DOUBLE_EQ(by_time[0].effect, 20.0);  // 60.5 -> 40.5 mean over both FIFO levels
    EXPECT_DOUBLE_EQ(*by_time[0].level_mean[1], 50.5);
    EXPECT_DOUBLE_EQ(by_time[1].effect, 1.0);
    const auto by_margin = rank_sensitivity(spec, records, fifo_margin_bytes);
    EXPECT_EQ(by_margin[0].axis, 1u);
    EXPECT_DOUBLE_EQ(*by_margin[0].level_mean[0], 0.0);     // 1024/2 - 512
    EXPECT_DOUBLE_EQ(*by_margin[0].level_mean[1], 2160.0);  // 5120/2 - 400
}

TEST(SweepResults, OfatJudgesEachLevelWithTheOtherAxesAtTheirBase) {
    const SweepSpec spec = two_axes(SweepDesign::kOfat);
    const std::vector<PointRecord> records = synthetic(spec);
    ASSERT_EQ(records.size(), 4u);
    const auto ranked = rank_sensitivity(spec, records, frame_time_ms);
    EXPECT_EQ(ranked[0].axis, 0u);
    // Base (500 MHz, 1024 B) is 61 ms; 720 MHz at 1024 B is 41 ms; the 5120 B point at 500 MHz
    // is not part of the clock axis's levels.
    EXPECT_DOUBLE_EQ(ranked[0].effect, 20.0);
    EXPECT_DOUBLE_EQ(ranked[1].effect, 1.0);
}

TEST(SweepResults, SummaryNamesWhereItBreaksAndMarksInterruption) {
    const SweepSpec spec = two_axes(SweepDesign::kFull);
    const std::vector<PointRecord> records = synthetic(spec);
    SweepStatus status;
    status.design_points = 6;
    status.assigned_points = 6;
    std::string md = make_summary_md(spec, records, status, {});
    EXPECT_EQ(md.find("INTERRUPTED"), std::string::npos);
    EXPECT_NE(md.find("Budget met at 0 of 6 completed points. First point that misses it: p0000 "
                      "(cpu.clock_mhz=500, vp.fifo_bytes=1024)."),
              std::string::npos)
        << md;
    EXPECT_NE(md.find("FIFO overruns at 1 of 6 completed points. First: p0000"), std::string::npos);
    EXPECT_NE(md.find("| 1 | cpu.clock_mhz | 20.000 |"), std::string::npos) << md;
    EXPECT_NE(md.find("| vp.fifo_bytes | 1024 | 3 | 0 | 1 | 0 | 0 | 51.000 | 0 |"),
              std::string::npos)
        << md;
    status.interrupted = true;
    md = make_summary_md(spec, records, status, {});
    EXPECT_NE(md.find("**INTERRUPTED**: 6 of 6 points"), std::string::npos);
}

TEST(SweepResults, APointCountsOnlyWithMatchingPointAndReportFiles) {
    const fs::path dir =
        fs::path(::testing::TempDir()) / ("sweep_point_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const SweepSpec spec = two_axes(SweepDesign::kFull);
    const SweepPoint p = generate_points(spec)[1];
    PointRecord r = record(p, 45, 300, 5120, false);
    EXPECT_EQ(load_point(dir, p, &r.config).state, PointRecord::State::kNotRun);
    write_json_atomic((dir / "point.json").string(), point_json(r));
    // Exit 1 without a report: the result was lost, so the point is not finished.
    EXPECT_EQ(load_point(dir, p, &r.config).state, PointRecord::State::kNotRun);
    json report = {{"config", r.config},
                   {"summary", r.summary},
                   {"verdict", {{"exit_code", 1}}},
                   {"host", {{"wall_s", 2.0}}}};
    write_json_atomic((dir / "report.json").string(), report);
    const PointRecord done = load_point(dir, p, &r.config);
    EXPECT_EQ(done.state, PointRecord::State::kCompleted);
    EXPECT_EQ(done.exit_code, 1);
    EXPECT_DOUBLE_EQ(*frame_time_ms(done), 45.0);
    // An interrupted run writes complete files of what it simulated: not the point's result.
    report["verdict"]["interrupted"] = true;
    write_json_atomic((dir / "report.json").string(), report);
    EXPECT_EQ(load_point(dir, p, &r.config).state, PointRecord::State::kNotRun);
    EXPECT_FALSE(is_finished_report(report, r.config));
    report["verdict"]["interrupted"] = false;
    write_json_atomic((dir / "report.json").string(), report);
    // Another configuration expected under the same id: not this point's result.
    json other = r.config;
    other["cpu.clock_mhz"] = 720.0;
    EXPECT_EQ(load_point(dir, p, &other).state, PointRecord::State::kNotRun);
    // A report of another configuration, or a truncated one, does not count either.
    report["config"] = other;
    write_json_atomic((dir / "report.json").string(), report);
    EXPECT_EQ(load_point(dir, p, &r.config).state, PointRecord::State::kNotRun);
    write_text_atomic((dir / "report.json").string(), "{\"config\": {");
    EXPECT_EQ(load_point(dir, p, nullptr).state, PointRecord::State::kNotRun);
    // A run that ended with exit 2 is a failed point, with its message.
    r.exit_code = 2;
    r.error = "dm642tb: --set: algo.window: too large";
    write_json_atomic((dir / "point.json").string(), point_json(r));
    const PointRecord failed = load_point(dir, p, &r.config);
    EXPECT_EQ(failed.state, PointRecord::State::kFailed);
    EXPECT_EQ(failed.error, r.error);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace dm642
