// The human report of `dm642tb run` (docs/report-format.md "report.md" and "figures"): the
// plots, the Fig. 9 images, Table 2 on traces/simple, Table 3 and the disparity accuracy on
// traces/default, every new file byte-identical across two runs, and a run without gnuplot.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

const std::string kSource = DM642_SOURCE_DIR;
const std::string kDefault = kSource + "/traces/default/scenario.yaml";

bool has(const std::string& text, const std::string& what) {
    return text.find(what) != std::string::npos;
}

nlohmann::json load_report(const fs::path& dir) {
    return nlohmann::json::parse(slurp((dir / "report.json").string()));
}

RunResult run_default(const fs::path& out, const std::string& tag, int frames) {
    return run_dm642tb(
        {"run", kDefault, "--set", "run.frames=" + std::to_string(frames), "--out", out.string()},
        tag);
}

int valued(const cv::Mat& bgr) {
    int n = 0;
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x)
            n += bgr.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0);
    }
    return n;
}

TEST(RunReport, DefaultTraceHasPlotsFig9StagesAccuracyAndTable3) {
    const fs::path out = fresh_dir("report_default");
    const RunResult r = run_default(out, "report_default", 2);
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    const nlohmann::json report = load_report(out);
    const std::string md = slurp((out / "report.md").string());

    // Plots: gnuplot is a Debian package of setup.sh; both SVGs are referenced by report.md.
    const nlohmann::json& figures = report["figures"];
    ASSERT_TRUE(figures["plots_note"].is_null()) << figures.dump();
    for (const char* key : {"frame_time", "fifo_fill"}) {
        const std::string name = figures["plots"][key].get<std::string>();
        const std::string svg = slurp((out / name).string());
        EXPECT_TRUE(has(svg, "<svg")) << name;
        EXPECT_TRUE(has(md, "](" + name + ")")) << name;
    }
    // The frame-time plot carries the budget and the paper's Table 3 mean as lines.
    const std::string frame_svg = slurp((out / "frame_time.svg").string());
    EXPECT_TRUE(has(frame_svg, "budget 39.000 ms")) << frame_svg.substr(0, 400);
    EXPECT_TRUE(has(frame_svg, "paper, Table 3 mean 39.30 ms"));
    EXPECT_TRUE(has(slurp((out / "fifo_fill.svg").string()), "VP1 Cr"));

    // Fig. 9: four images of the captured field's size; each filter removes disparities, so
    // the three maps differ and the number of coloured pixels falls stage by stage.
    const nlohmann::json& fig9 = figures["fig9"];
    ASSERT_TRUE(fig9.is_object()) << figures.dump();
    EXPECT_EQ(fig9["frame"], 0);
    std::vector<cv::Mat> maps;
    for (const char* key : {"raw", "confidence", "final"}) {
        const std::string name = fig9[key].get<std::string>();
        EXPECT_TRUE(has(md, "](" + name + ")")) << name;
        const cv::Mat img = cv::imread((out / name).string(), cv::IMREAD_COLOR);
        ASSERT_FALSE(img.empty()) << name;
        EXPECT_EQ(img.cols, 360);
        EXPECT_EQ(img.rows, 288);
        EXPECT_EQ(valued(img), fig9["valid_pixels"][key].get<int>()) << name;
        maps.push_back(img);
    }
    const cv::Mat left = cv::imread((out / "fig9_left.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(left.empty());
    EXPECT_EQ(left.channels(), 1);
    EXPECT_EQ(left.size(), maps[0].size());
    const auto& vp = fig9["valid_pixels"];
    EXPECT_GT(vp["raw"].get<int>(), vp["confidence"].get<int>());
    EXPECT_GT(vp["confidence"].get<int>(), vp["final"].get<int>());
    EXPECT_EQ(vp["final"].get<int64_t>(), report["frames"][0]["valid_points"].get<int64_t>());
    EXPECT_NE(slurp((out / "fig9_raw.png").string()),
              slurp((out / "fig9_confidence.png").string()));
    EXPECT_NE(slurp((out / "fig9_confidence.png").string()),
              slurp((out / "fig9_final.png").string()));

    // Disparity accuracy against tsukuba's GT mapped into the 360x288 field: a wrong mapping
    // (scale, offset or field) puts most pixels several px off, so the mean error tells.
    const nlohmann::json& a = report["summary"]["disparity_accuracy"];
    ASSERT_TRUE(a.is_object()) << report["summary"].dump();
    EXPECT_EQ(a["frame"], 0);
    EXPECT_GT(a["gt_pixels"].get<int64_t>(), 360 * 270 * 3 / 4);  // the fit leaves 9 black rows
    EXPECT_LE(a["gt_pixels"].get<int64_t>(), 360 * 270);
    EXPECT_GT(a["valued_pixels"].get<int64_t>(), 0);
    EXPECT_LE(a["valued_pixels"].get<int64_t>(), vp["final"].get<int64_t>());
    EXPECT_NEAR(a["density"].get<double>(),
                a["valued_pixels"].get<double>() / a["gt_pixels"].get<double>(), 1e-12);
    EXPECT_LT(a["mean_abs_error_px"].get<double>(), 1.0);
    EXPECT_LE(a["bad2"].get<double>(), a["bad1"].get<double>());
    EXPECT_TRUE(has(md, "disparity vs GT, frame 0: bad-1 / bad-2"));

    // Table 3: host kernel times only in report.json host, DSP columns in report.md.
    const nlohmann::json& host = report["host"];
    ASSERT_TRUE(host.contains("kernels_ms")) << host.dump();
    for (const char* k : {"gaussian", "prefilter", "sobel", "features", "match", "confidence",
                          "left_right", "triangulation"}) {
        ASSERT_TRUE(host["kernels_ms"].contains(k)) << k;
        EXPECT_GE(host["kernels_ms"][k].get<double>(), 0.0) << k;
        EXPECT_TRUE(has(md, std::string("| ") + k + " |")) << k;
        EXPECT_TRUE(has(r.err, std::string("dm642tb: Table 3, frame 0: ") + k)) << k;
    }
    EXPECT_EQ(host["kernels_frame"], 0);
    EXPECT_GT(host["kernels_ms"]["match"].get<double>(), 0.0);
    EXPECT_TRUE(has(md, "751.12 (750.92..751.40, 10 runs)")) << md;
    EXPECT_TRUE(has(md, "39.30 (39.05..39.54, 10 runs)")) << md;
    EXPECT_FALSE(has(md, std::to_string(host["kernels_ms"]["match"].get<double>())));
    // The DSP column adds up to the charged cycles of the frame.
    int64_t charged = 0;
    for (const auto& k : report["frames"][0]["kernels"])
        charged += k["cpu_cycles"].get<int64_t>() + k["stall_cycles"].get<int64_t>();
    EXPECT_TRUE(has(md, "| **total** | | " + std::to_string(charged) + " |")) << md;

    // The progress line has an ETA.
    EXPECT_TRUE(has(r.err, ", ETA ")) << r.err;
}

TEST(RunReport, EveryOutputButReportJsonHostIsByteIdenticalAcrossTwoRuns) {
    const fs::path a = fresh_dir("report_repeat_a");
    const fs::path b = fresh_dir("report_repeat_b");
    const RunResult ra = run_default(a, "report_repeat_a", 2);
    const RunResult rb = run_default(b, "report_repeat_b", 2);
    ASSERT_EQ(ra.exit_code, rb.exit_code);
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(a))
        names.insert(e.path().filename().string());
    for (const char* expected :
         {"frame_time.svg", "fifo_fill.svg", "fig9_left.png", "fig9_raw.png", "fig9_confidence.png",
          "fig9_final.png", "fig9_scale.png", "report.md", "frames.csv"})
        EXPECT_EQ(names.count(expected), 1u) << expected;
    for (const std::string& n : names) {
        ASSERT_TRUE(fs::exists(b / n)) << n;
        if (n == "report.json")
            continue;
        EXPECT_TRUE(slurp((a / n).string()) == slurp((b / n).string())) << n << " differs";
    }
    nlohmann::json ja = load_report(a);
    nlohmann::json jb = load_report(b);
    ja.erase("host");
    jb.erase("host");
    EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(RunReport, WithoutGnuplotTheReportSaysSoInOneLineAndTheRunStillFinishes) {
    const fs::path with = fresh_dir("report_gnuplot");
    const RunResult r_with = run_default(with, "report_gnuplot", 1);
    const fs::path out = fresh_dir("report_no_gnuplot");
    setenv("DM642TB_GNUPLOT", (out / "no-such-gnuplot").c_str(), 1);
    const RunResult r = run_default(out, "report_no_gnuplot", 1);
    unsetenv("DM642TB_GNUPLOT");
    EXPECT_EQ(r.exit_code, r_with.exit_code) << r.err;
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    EXPECT_FALSE(fs::exists(out / "frame_time.svg"));
    EXPECT_FALSE(fs::exists(out / "fifo_fill.svg"));
    EXPECT_TRUE(fs::exists(out / "fig9_final.png"));  // the images need no gnuplot
    const nlohmann::json report = load_report(out);
    ASSERT_TRUE(report["figures"]["plots_note"].is_string());
    EXPECT_TRUE(has(report["figures"]["plots_note"].get<std::string>(), "no-such-gnuplot"));
    const std::string md = slurp((out / "report.md").string());
    size_t notes = 0;
    for (size_t p = md.find("No plot: "); p != std::string::npos; p = md.find("No plot: ", p + 1))
        ++notes;
    EXPECT_EQ(notes, 2u) << md;  // one line in each plot's section
    EXPECT_TRUE(has(r.err, "dm642tb: warning: no plots:")) << r.err;
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_FALSE(has(e.path().filename().string(), ".tmp")) << e.path();
}

// The plots come from one gnuplot process; when that fails, each is drawn on its own, so a
// plot that gnuplot can draw is still there and the note names the one it cannot. The stand-in
// gnuplot refuses any script with the FIFO plot in it and writes a stub SVG otherwise.
TEST(RunReport, APlotGnuplotFailsOnDoesNotCostTheOther) {
    const fs::path out = fresh_dir("report_one_plot_fails");
    const fs::path fake = out.parent_path() / "report_one_plot_fails_gnuplot.sh";
    {
        std::ofstream f(fake);
        f << "#!/bin/sh\n"
             "grep -q 'FIFO fill' \"$1\" && exit 3\n"
             "out=$(sed -n 's/^set output \"\\(.*\\)\"$/\\1/p' \"$1\" | head -n 1)\n"
             "echo '<svg/>' > \"$out\"\n";
    }
    fs::permissions(fake, fs::perms::owner_all);
    setenv("DM642TB_GNUPLOT", fake.c_str(), 1);
    const RunResult r = run_default(out, "report_one_plot_fails", 1);
    unsetenv("DM642TB_GNUPLOT");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    EXPECT_EQ(slurp((out / "frame_time.svg").string()), "<svg/>\n");
    EXPECT_FALSE(fs::exists(out / "fifo_fill.svg"));
    const nlohmann::json report = load_report(out);
    EXPECT_EQ(report["figures"]["plots"].value("frame_time", ""), "frame_time.svg");
    EXPECT_FALSE(report["figures"]["plots"].contains("fifo_fill"));
    ASSERT_TRUE(report["figures"]["plots_note"].is_string());
    EXPECT_TRUE(has(report["figures"]["plots_note"].get<std::string>(), "exit status 3"))
        << report["figures"]["plots_note"];
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_FALSE(has(e.path().filename().string(), ".tmp")) << e.path();
}

// The paper's Table 2 (actual distance, measured distance), the oracle of this test.
struct PaperRow {
    double actual_cm;
    double measured_cm;
};
const PaperRow kTable2[] = {{120, 119.54}, {107, 106.50}, {91, 90.75}, {90, 89.69}, {82, 81.67},
                            {81, 81.18},   {75, 75.22},   {73, 73.20}, {67, 66.66}, {64, 64.31}};

TEST(RunReport, FiguresOffDrawsNothingRemovesStaleFiguresAndSaysSo) {
    const fs::path out = fresh_dir("report_figures_off");
    run_default(out, "report_figures_on", 1);
    ASSERT_TRUE(fs::exists(out / "frame_time.svg"));
    ASSERT_TRUE(fs::exists(out / "fig9_final.png"));
    const RunResult r = run_dm642tb({"run", kDefault, "--set", "run.frames=1", "--set",
                                     "run.figures=false", "--out", out.string()},
                                    "report_figures_off");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    for (const char* name : {"frame_time.svg", "fifo_fill.svg", "fig9_left.png", "fig9_raw.png",
                             "fig9_confidence.png", "fig9_final.png", "fig9_scale.png"})
        EXPECT_FALSE(fs::exists(out / name)) << name;
    const nlohmann::json figures = load_report(out)["figures"];
    EXPECT_TRUE(figures["plots"].empty()) << figures.dump();
    EXPECT_TRUE(figures["fig9"].is_null());
    EXPECT_EQ(figures["plots_note"], "not drawn (run.figures=false)");
    const std::string md = slurp((out / "report.md").string());
    EXPECT_TRUE(has(md, "No plot: not drawn (run.figures=false).")) << md;
    EXPECT_FALSE(has(md, "## Fig. 9"));
    EXPECT_FALSE(has(r.err, "no plots")) << r.err;  // asked for, not a warning
}

TEST(RunReport, SimpleTracePutsTable2SideBySide) {
    const fs::path out = fresh_dir("report_simple");
    const RunResult r = run_dm642tb(
        {"run", kSource + "/traces/simple/scenario.yaml", "--out", out.string()}, "report_simple");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    const nlohmann::json report = load_report(out);
    const std::string md = slurp((out / "report.md").string());
    ASSERT_TRUE(has(md, "## Table 2")) << md;
    double paper_error_sum = 0;
    size_t rows = 0;
    for (const auto& f : report["frames"]) {
        const PaperRow& row = kTable2[f["field"][0].get<size_t>() % 10];
        ASSERT_FALSE(f["truth_cm"].is_null());
        EXPECT_DOUBLE_EQ(f["truth_cm"].get<double>(), row.actual_cm);
        ASSERT_FALSE(f["reference_cm"].is_null());
        EXPECT_DOUBLE_EQ(f["reference_cm"].get<double>(), row.measured_cm);
        ASSERT_FALSE(f["distance_cm"].is_null());
        const double ours = f["distance_cm"].get<double>();
        const double paper_accuracy =
            100.0 - std::abs(row.measured_cm - row.actual_cm) / row.actual_cm * 100.0;
        const double our_accuracy = 100.0 - std::abs(ours - row.actual_cm) / row.actual_cm * 100.0;
        const std::string line =
            fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |",
                        f["index"].get<uint64_t>(), f["field"][0].get<uint64_t>(), row.actual_cm,
                        row.measured_cm, paper_accuracy, ours, our_accuracy);
        EXPECT_TRUE(has(md, line)) << line << "\n" << md;
        paper_error_sum += 100.0 - paper_accuracy;
        ++rows;
    }
    ASSERT_GE(rows, 5u) << r.err;
    EXPECT_NEAR(report["summary"]["reference_error_pct"].get<double>(),
                paper_error_sum / static_cast<double>(rows), 1e-9);
    EXPECT_TRUE(has(md, fmt::format("reference {:.3f} %",
                                    report["summary"]["reference_error_pct"].get<double>())));
    // The target: our mean relative error at most the paper's 0.37 %, with the
    // distance taken on the board (ground_truth.roi) as the paper's single-point distances.
    EXPECT_EQ(report["scenario"]["ground_truth"]["roi"], nlohmann::json({190, 134, 32, 21}));
    EXPECT_LE(report["summary"]["range_error_pct"].get<double>(), 0.37);
    // The scenario's own gate (expect.accuracy_pct 99, the paper's "more than 99%").
    bool gated = false;
    for (const auto& c : report["checks"]) {
        if (c["name"] == "accuracy") {
            gated = true;
            EXPECT_TRUE(c["pass"].get<bool>()) << c.dump();
        }
    }
    EXPECT_TRUE(gated);
}

TEST(RunReport, GroundTruthRoiOutsideTheCapturedFieldExits2NamingTheField) {
    const fs::path out = fresh_dir("report_roi_outside");
    const RunResult r = run_dm642tb(
        {"run", kSource + "/tests/data/scenarios/report/roi_outside.yaml", "--out", out.string()},
        "report_roi_outside");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(has(r.err,
                    "roi_outside.yaml: ground_truth.roi: [350, 134, 32, 21] is not inside "
                    "the 360x288 captured field"))
        << r.err;
    EXPECT_FALSE(fs::exists(out / "report.json"));
}

}  // namespace
}  // namespace dm642
