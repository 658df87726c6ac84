// The comparison rules of `dm642tb compare` (tb/compare/compare.h, docs/regression.md) on
// small reports built here: what regresses, what passes, which inputs are errors, and that the
// JUnit XML is read back by a real XML parser with one testcase per figure.
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "kernels/errors.h"
#include "tb/compare/compare.h"

namespace dm642 {
namespace {

using nlohmann::json;

json kernel(const std::string& name, uint64_t cpu, uint64_t stall) {
    return {{"name", name}, {"cpu_cycles", cpu}, {"stall_cycles", stall}};
}

// A schema-1 report with the keys a run writes that compare reads, two frames of two kernels.
json make_report() {
    json r;
    r["schema_version"] = 1;
    r["summary"] = {{"frames", 17},
                    {"frame_time_ms", {{"mean", 40.0}, {"max", 41.0}, {"p99", 41.0}}},
                    {"budget_ms", 39.0},
                    {"budget_pass", false},
                    {"fifo_overruns", 0},
                    {"max_fifo_fill_bytes", 360},
                    {"frames_dropped", 8},
                    {"buffer_races", 10},
                    {"range_error_pct", 0.25},
                    {"cpu_load", 0.9},
                    {"emif_utilization", 0.1}};
    r["frames"] = json::array();
    r["frames"].push_back(
        {{"index", 0},
         {"ranging_ms", 40.0},
         {"kernels", {kernel("gaussian", 1000, 400), kernel("match", 10000, 2000)}}});
    r["frames"].push_back(
        {{"index", 1},
         {"ranging_ms", 41.0},
         {"kernels", {kernel("gaussian", 2000, 600), kernel("match", 10000, 2000)}}});
    r["checks"] = json::array({{{"name", "budget"}, {"pass", false}, {"detail", ""}},
                               {{"name", "fifo_overruns"}, {"pass", true}, {"detail", ""}}});
    r["config"] = {{"cpu.clock_mhz", 600.0}, {"l2.cache_kb", 64}};
    r["scenario"] = {{"name", "trace"},
                     {"path", "traces/trace/scenario.yaml"},
                     {"frames", {{"count", 25}, {"pairs", {{{"left", "traces/trace/l.png"}}}}}}};
    return r;
}

Comparison compare(const json& current, const json& baseline, double tolerance_pct = 1.0,
                   bool strict = false) {
    CompareOptions o;
    o.tolerance_pct = tolerance_pct;
    o.strict_config = strict;
    return compare_reports(parse_report(current.dump(), "new.json"), "new.json",
                           parse_report(baseline.dump(), "base.json"), "base.json", o);
}

const Figure& figure(const Comparison& c, const std::string& name) {
    for (const Figure& f : c.figures) {
        if (f.name == name)
            return f;
    }
    throw std::runtime_error("no figure " + name);
}

std::string input_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

TEST(Compare, IdenticalReportsHaveNoRegressionAndNoDifference) {
    const Comparison c = compare(make_report(), make_report());
    EXPECT_EQ(c.regressions(), 0u);
    EXPECT_EQ(c.improvements(), 0u);
    EXPECT_TRUE(c.differences.empty());
    EXPECT_EQ(c.scenario, "trace");
    for (const Figure& f : c.figures) {
        if (f.kind != FigureKind::kUtilization && f.kind != FigureKind::kHost) {
            EXPECT_EQ(f.verdict, Verdict::kSame) << f.name;
        }
    }
}

TEST(Compare, FrameTimeWorseBeyondToleranceIsARegression) {
    json now = make_report();
    now["summary"]["frame_time_ms"]["mean"] = 40.0 * 1.02;
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(figure(c, "frame_time_ms.mean").verdict, Verdict::kRegression);
    EXPECT_NEAR(*figure(c, "frame_time_ms.mean").delta_pct(), 2.0, 1e-9);
    EXPECT_EQ(c.regressions(), 1u);
    const std::vector<std::string> lines = regression_lines(c);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("frame_time_ms.mean"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("+2.00%"), std::string::npos) << lines[0];
}

TEST(Compare, FrameTimeWorseWithinToleranceOrExactlyAtItPasses) {
    json now = make_report();
    now["summary"]["frame_time_ms"]["mean"] = 40.0 * 1.005;
    now["summary"]["frame_time_ms"]["max"] = 41.0 * 1.01;  // exactly the 1% tolerance
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(figure(c, "frame_time_ms.mean").verdict, Verdict::kWithinTolerance);
    EXPECT_EQ(figure(c, "frame_time_ms.max").verdict, Verdict::kWithinTolerance);
    EXPECT_EQ(c.regressions(), 0u);
}

TEST(Compare, ImprovementsAreReportedNotFailed) {
    json now = make_report();
    now["summary"]["frame_time_ms"]["mean"] = 28.0;
    now["summary"]["frames_dropped"] = 0;
    now["summary"]["frames"] = 25;
    now["frames"][0]["kernels"][1]["cpu_cycles"] = 5000;
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(c.regressions(), 0u);
    EXPECT_EQ(figure(c, "frame_time_ms.mean").verdict, Verdict::kBetter);
    EXPECT_NEAR(*figure(c, "frame_time_ms.mean").delta_pct(), -30.0, 1e-9);
    EXPECT_EQ(figure(c, "frames_dropped").verdict, Verdict::kBetter);
    EXPECT_EQ(figure(c, "frames").verdict, Verdict::kBetter);  // more pairs ranged
    EXPECT_EQ(figure(c, "match.cpu_cycles").verdict, Verdict::kBetter);
    EXPECT_GE(c.improvements(), 4u);
}

TEST(Compare, ToleranceOptionSetsTheTimeAndCycleTolerance) {
    json now = make_report();
    now["summary"]["frame_time_ms"]["mean"] = 40.0 * 1.03;
    now["frames"][1]["kernels"][1]["stall_cycles"] = 2100;  // mean 2000 -> 2050, +2.5%
    EXPECT_EQ(compare(now, make_report(), 1.0).regressions(), 2u);
    const Comparison loose = compare(now, make_report(), 5.0);
    EXPECT_EQ(loose.regressions(), 0u);
    EXPECT_EQ(figure(loose, "match.stall_cycles").verdict, Verdict::kWithinTolerance);

    json tiny = make_report();
    tiny["summary"]["frame_time_ms"]["p99"] = 41.0001;
    EXPECT_EQ(figure(compare(tiny, make_report(), 0.0), "frame_time_ms.p99").verdict,
              Verdict::kRegression);
    EXPECT_EQ(figure(compare(tiny, make_report(), 1.0), "frame_time_ms.p99").verdict,
              Verdict::kWithinTolerance);
}

TEST(Compare, CountsHaveZeroToleranceWhateverTheTimeTolerance) {
    json now = make_report();
    now["summary"]["fifo_overruns"] = 1;  // 0 -> 1
    now["summary"]["buffer_races"] = 11;  // +10%
    now["summary"]["max_fifo_fill_bytes"] = 361;
    now["summary"]["frames"] = 16;  // one pair fewer ranged
    const Comparison c = compare(now, make_report(), 50.0);
    EXPECT_EQ(figure(c, "fifo_overruns").verdict, Verdict::kRegression);
    EXPECT_FALSE(figure(c, "fifo_overruns").delta_pct());  // from 0: no percentage
    EXPECT_EQ(figure(c, "buffer_races").verdict, Verdict::kRegression);
    EXPECT_EQ(figure(c, "max_fifo_fill_bytes").verdict, Verdict::kRegression);
    EXPECT_EQ(figure(c, "frames").verdict, Verdict::kRegression);
    EXPECT_EQ(figure(c, "frame_time_ms.mean").verdict, Verdict::kSame);
    EXPECT_EQ(c.regressions(), 4u);
}

TEST(Compare, KernelFiguresAreMeansOverFramesAndNameTheKernel) {
    const Comparison same = compare(make_report(), make_report());
    EXPECT_DOUBLE_EQ(*figure(same, "gaussian.cpu_cycles").baseline, 1500.0);
    EXPECT_DOUBLE_EQ(*figure(same, "gaussian.stall_cycles").baseline, 500.0);
    EXPECT_DOUBLE_EQ(*figure(same, "all kernels.total_cycles").baseline,
                     (1400 + 12000 + 2600 + 12000) / 2.0);

    json now = make_report();
    now["frames"][0]["kernels"][0]["stall_cycles"] = 440;  // mean 500 -> 520, +4%
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(figure(c, "gaussian.stall_cycles").verdict, Verdict::kRegression);
    EXPECT_EQ(figure(c, "gaussian.cpu_cycles").verdict, Verdict::kSame);
    // 14000 -> 14020 cycles per frame in all: +0.14%, inside 1%.
    EXPECT_EQ(figure(c, "all kernels.total_cycles").verdict, Verdict::kWithinTolerance);
    EXPECT_EQ(c.regressions(), 1u);
}

TEST(Compare, AKernelOnlyOneSideHasIsShownNotGatedUnlessTheNewRunLostIt) {
    json now = make_report();
    for (auto& f : now["frames"])
        f["kernels"].push_back(kernel("extra", 10, 1));
    EXPECT_EQ(figure(compare(now, make_report()), "extra.cpu_cycles").verdict, Verdict::kNotGated);
    // The baseline's kernel is gone from the new run: its cycles cannot be vouched for.
    EXPECT_EQ(figure(compare(make_report(), now), "extra.cpu_cycles").verdict,
              Verdict::kRegression);
}

TEST(Compare, ACheckThatPassedAndNowFailsIsARegression) {
    json now = make_report();
    now["checks"][1]["pass"] = false;  // fifo_overruns: pass -> fail
    now["checks"][0]["pass"] = true;   // budget: fail -> pass
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(figure(c, "fifo_overruns").group, "kpi");
    bool seen = false;
    for (const Figure& f : c.figures) {
        if (f.group == "check" && f.name == "fifo_overruns") {
            EXPECT_EQ(f.verdict, Verdict::kRegression);
            seen = true;
        }
        if (f.group == "check" && f.name == "budget") {
            EXPECT_EQ(f.verdict, Verdict::kBetter);
        }
    }
    EXPECT_TRUE(seen);
    EXPECT_EQ(c.regressions(), 1u);
}

TEST(Compare, AFailingCheckTheBaselineDidNotRunIsARegressionAPassingOneIsNot) {
    json now = make_report();
    now["checks"].push_back({{"name", "completion"}, {"pass", false}, {"detail", ""}});
    now["checks"].push_back({{"name", "faults"}, {"pass", true}, {"detail", ""}});
    const Comparison c = compare(now, make_report());
    EXPECT_EQ(c.regressions(), 1u);
    for (const Figure& f : c.figures) {
        if (f.name == "completion") {
            EXPECT_EQ(f.verdict, Verdict::kRegression);
        }
        if (f.name == "faults") {
            EXPECT_EQ(f.verdict, Verdict::kNotGated);
        }
    }
}

TEST(Compare, ANegativeOrNotANumberToleranceIsAnInputError) {
    for (double t : {-1.0, std::nan(""), HUGE_VAL}) {
        const std::string e = input_error([&] { compare(make_report(), make_report(), t); });
        EXPECT_EQ(e.rfind("--tolerance: expected a non-negative number of %", 0), 0u) << e;
    }
}

TEST(Compare, UtilisationAndHostFiguresAreShownButNeverGate) {
    json now = make_report();
    json base = make_report();
    now["summary"]["cpu_load"] = 0.99;
    now["summary"]["emif_utilization"] = 0.9;
    now["host"] = {{"wall_s", 100.0}, {"sim_s", 1.0}, {"sim_to_wall", 0.01}, {"peak_rss_mb", 900}};
    base["host"] = {{"wall_s", 1.0}, {"sim_s", 1.0}, {"sim_to_wall", 1.0}, {"peak_rss_mb", 100}};
    const Comparison c = compare(now, base);
    EXPECT_EQ(c.regressions(), 0u);
    EXPECT_EQ(figure(c, "cpu_load").verdict, Verdict::kNotGated);
    EXPECT_EQ(figure(c, "wall_s").verdict, Verdict::kNotGated);
    EXPECT_DOUBLE_EQ(*figure(c, "wall_s").current, 100.0);
    // A baseline without host (as update-baselines.sh stores them) compares as well.
    EXPECT_FALSE(figure(compare(now, make_report()), "wall_s").baseline);
}

TEST(Compare, AFigureTheNewRunLostIsARegressionOneItGainedIsNot) {
    json none = make_report();
    none["summary"]["frame_time_ms"] = {{"mean", nullptr}, {"max", nullptr}, {"p99", nullptr}};
    none["summary"]["range_error_pct"] = nullptr;
    const Comparison lost = compare(none, make_report());
    EXPECT_EQ(figure(lost, "frame_time_ms.mean").verdict, Verdict::kRegression);
    EXPECT_EQ(figure(lost, "range_error_pct").verdict, Verdict::kRegression);
    const Comparison gained = compare(make_report(), none);
    EXPECT_EQ(figure(gained, "range_error_pct").verdict, Verdict::kNotGated);
    EXPECT_EQ(figure(compare(none, none), "range_error_pct").verdict, Verdict::kNotAvailable);
}

// Each bad report, and the message that must name its file and field.
struct BadReport {
    const char* what;
    std::function<std::string()> text;
    const char* message;
};

TEST(Compare, MalformedReportsAreInputErrorsNamingTheFileAndField) {
    auto with = [](const std::function<void(json&)>& edit) {
        return [edit]() {
            json r = make_report();
            edit(r);
            return r.dump();
        };
    };
    const std::vector<BadReport> cases = {
        {"empty", [] { return std::string(); }, "new.json: not valid JSON: "},
        {"truncated", [] { return make_report().dump().substr(0, 50); },
         "new.json: not valid JSON: parse error at line 1, column 51"},
        {"array", [] { return std::string("[1, 2]"); },
         "new.json: expected a report.json object, got array"},
        {"no schema", with([](json& r) { r.erase("schema_version"); }),
         "new.json: schema_version: missing key"},
        {"schema 2", with([](json& r) { r["schema_version"] = 2; }),
         "new.json: schema_version: is 2, this dm642tb compares version 1 reports"},
        {"schema text", with([](json& r) { r["schema_version"] = "1"; }),
         "new.json: schema_version: expected an integer, got string \"1\""},
        {"no summary", with([](json& r) { r.erase("summary"); }), "new.json: summary: missing key"},
        {"no overruns", with([](json& r) { r["summary"].erase("fifo_overruns"); }),
         "new.json: summary.fifo_overruns: missing key"},
        {"p99 text", with([](json& r) { r["summary"]["frame_time_ms"]["p99"] = "fast"; }),
         "new.json: summary.frame_time_ms.p99: expected a number or null, got string \"fast\""},
        {"negative races", with([](json& r) { r["summary"]["buffer_races"] = -1; }),
         "new.json: summary.buffer_races: expected a non-negative number, got -1"},
        {"null drops", with([](json& r) { r["summary"]["frames_dropped"] = nullptr; }),
         "new.json: summary.frames_dropped: expected a number, got null"},
        {"kernel cycles", with([](json& r) { r["frames"][1]["kernels"][0].erase("cpu_cycles"); }),
         "new.json: frames[1].kernels[0].cpu_cycles: missing key"},
        {"frames object", with([](json& r) { r["frames"] = json::object(); }),
         "new.json: frames: expected an array, got object {}"},
        {"check pass", with([](json& r) { r["checks"][0]["pass"] = 1; }),
         "new.json: checks[0].pass: expected true or false, got number 1"},
        {"no config", with([](json& r) { r.erase("config"); }), "new.json: config: missing key"},
        {"no scenario name", with([](json& r) { r["scenario"].erase("name"); }),
         "new.json: scenario.name: missing key"},
        {"bad host", with([](json& r) {
             r["host"] = {{"wall_s", 1.0}};
         }),
         "new.json: host.sim_s: missing key"},
    };
    for (const BadReport& b : cases) {
        const std::string text = b.text();
        const std::string e = input_error([&] { parse_report(text, "new.json"); });
        EXPECT_EQ(e.rfind(b.message, 0), 0u) << b.what << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << b.what << ": " << e;
    }
}

TEST(Compare, AMissingFileIsAnInputErrorNamingIt) {
    const std::string missing = std::string(DM642_SOURCE_DIR) + "/no/such/report.json";
    const std::string e = input_error([&] { load_report(missing); });
    EXPECT_NE(e.find(missing), std::string::npos) << e;
}

TEST(Compare, ReportsOfDifferentScenariosDoNotCompare) {
    json other = make_report();
    other["scenario"]["name"] = "simple";
    const std::string e = input_error([&] { compare(other, make_report()); });
    EXPECT_EQ(e.rfind("new.json: scenario.name: \"simple\", but base.json is a report of "
                      "\"trace\"",
                      0),
              0u)
        << e;
}

TEST(Compare, ConfigDifferencesAreListedAndWithStrictConfigAreAnError) {
    json now = make_report();
    now["config"]["cpu.clock_mhz"] = 500.0;
    now["config"]["new.param"] = 1;
    const Comparison c = compare(now, make_report());
    ASSERT_EQ(c.differences.size(), 2u);
    EXPECT_EQ(c.differences[0].field, "config.cpu.clock_mhz");
    EXPECT_EQ(c.differences[0].baseline, "600");
    EXPECT_EQ(c.differences[0].current, "500");
    EXPECT_EQ(c.differences[1].field, "config.new.param");
    EXPECT_EQ(c.differences[1].baseline, "(missing)");
    const std::string e = input_error([&] { compare(now, make_report(), 1.0, true); });
    EXPECT_EQ(e.rfind("new.json: config.cpu.clock_mhz: 500 here, 600 in base.json "
                      "(--strict-config; 2 difference(s) in all)",
                      0),
              0u)
        << e;
    // An integer and a float of the same value are the same parameter value.
    json same = make_report();
    same["config"]["cpu.clock_mhz"] = 600;
    EXPECT_TRUE(compare(same, make_report(), 1.0, true).differences.empty());
}

TEST(Compare, ScenarioPathsMatchFromAnotherWorkingDirectoryButNotAnotherFile) {
    json abs = make_report();
    abs["scenario"]["path"] = "/home/ci/repo/traces/trace/scenario.yaml";
    abs["scenario"]["frames"]["pairs"][0]["left"] = "/home/ci/repo/traces/trace/l.png";
    abs["scenario"]["faults"] = {{{"where", "/home/ci/repo/traces/trace/scenario.yaml:23:5"}}};
    json rel = make_report();
    rel["scenario"]["faults"] = {{{"where", "traces/trace/scenario.yaml:23:5"}}};
    EXPECT_TRUE(compare(abs, rel, 1.0, true).differences.empty());

    json other = make_report();
    other["scenario"]["frames"]["pairs"][0]["left"] = "traces/trace/xl.png";
    other["scenario"]["frames"]["count"] = 10;
    const Comparison c = compare(other, make_report());
    ASSERT_EQ(c.differences.size(), 2u);
    EXPECT_EQ(c.differences[0].field, "scenario.frames.count");
    EXPECT_EQ(c.differences[1].field, "scenario.frames.pairs[0].left");
}

TEST(Compare, MarkdownHasARowPerKpiCheckAndKernelFigure) {
    json now = make_report();
    now["summary"]["frame_time_ms"]["mean"] = 48.0;
    const std::string md = comparison_markdown(compare(now, make_report()));
    EXPECT_NE(md.find("**Verdict: REGRESSION**: 1 of"), std::string::npos) << md;
    EXPECT_NE(md.find("| frame_time_ms.mean | 40.0000 | 48.0000 | +8.0000 | +20.00% | 1% | "
                      "**REGRESSION** |"),
              std::string::npos)
        << md;
    EXPECT_NE(md.find("| fifo_overruns | 0 | 0 | 0 | +0.00% | exact | same |"), std::string::npos)
        << md;
    EXPECT_NE(md.find("| gaussian | stall | 500.0 | 500.0 | +0.00% | 1% | same |"),
              std::string::npos)
        << md;
    EXPECT_NE(md.find("| budget | FAIL | FAIL | same |"), std::string::npos) << md;
    EXPECT_NE(md.find("| cpu_load | 0.9000 | 0.9000 | 0.0000 | +0.00% | not gated | not gated |"),
              std::string::npos)
        << md;
    EXPECT_NE(comparison_markdown(compare(make_report(), make_report()))
                  .find("**Verdict: PASS**: no regression"),
              std::string::npos);
}

// The JUnit document read back with libxml2: a tree of testsuites/testsuite/testcase whose
// counts match the attributes, with a <failure> exactly where a figure regressed.
struct JunitTree {
    bool parsed = false;
    std::string root;
    int suite_tests = -1;
    int suite_failures = -1;
    std::vector<std::string> cases;   // classname/name
    std::vector<std::string> failed;  // classname/name of cases with a <failure>
};

std::string attr(xmlNode* n, const char* name) {
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (!v)
        return "";
    std::string s(reinterpret_cast<const char*>(v));
    xmlFree(v);
    return s;
}

bool is(xmlNode* n, const char* name) {
    return n->type == XML_ELEMENT_NODE &&
           xmlStrcmp(n->name, reinterpret_cast<const xmlChar*>(name)) == 0;
}

JunitTree read_junit(const std::string& text) {
    JunitTree t;
    xmlDoc* doc = xmlReadMemory(text.data(), static_cast<int>(text.size()), "junit.xml", nullptr,
                                XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!doc)
        return t;
    t.parsed = true;
    xmlNode* root = xmlDocGetRootElement(doc);
    t.root = reinterpret_cast<const char*>(root->name);
    for (xmlNode* suite = root->children; suite; suite = suite->next) {
        if (!is(suite, "testsuite"))
            continue;
        t.suite_tests = std::stoi(attr(suite, "tests"));
        t.suite_failures = std::stoi(attr(suite, "failures"));
        for (xmlNode* tc = suite->children; tc; tc = tc->next) {
            if (!is(tc, "testcase"))
                continue;
            const std::string id = attr(tc, "classname") + "/" + attr(tc, "name");
            t.cases.push_back(id);
            for (xmlNode* ch = tc->children; ch; ch = ch->next) {
                if (is(ch, "failure"))
                    t.failed.push_back(id);
            }
        }
    }
    xmlFreeDoc(doc);
    return t;
}

TEST(Compare, JunitIsWellFormedWithATestcasePerFigureAndAFailurePerRegression) {
    json now = make_report();
    json base = make_report();
    // Characters XML must escape, in names that reach attributes and text.
    now["scenario"]["name"] = base["scenario"]["name"] = "a&b <\"c\">";
    now["frames"][0]["kernels"][1]["name"] = now["frames"][1]["kernels"][1]["name"] = "m<&>";
    base["frames"][0]["kernels"][1]["name"] = base["frames"][1]["kernels"][1]["name"] = "m<&>";
    now["summary"]["buffer_races"] = 12;
    now["frames"][0]["kernels"][1]["cpu_cycles"] = 12000;  // m<&> cpu mean +10%
    const Comparison c = compare(now, base);
    ASSERT_EQ(c.regressions(), 3u);  // buffer_races, m<&>.cpu_cycles, all kernels
    const JunitTree t = read_junit(comparison_junit(c));
    ASSERT_TRUE(t.parsed);
    EXPECT_EQ(t.root, "testsuites");
    // 11 KPIs + 2 checks + 3 kernel cases (gaussian, m<&>, all kernels).
    EXPECT_EQ(t.cases.size(), 16u);
    EXPECT_EQ(t.suite_tests, 16);
    EXPECT_EQ(t.suite_failures, 3);
    const std::string suite = "dm642tb.compare.a&b <\"c\">";
    EXPECT_EQ(t.failed,
              (std::vector<std::string>{suite + ".kpi/buffer_races", suite + ".kernel/m<&>",
                                        suite + ".kernel/all kernels"}));

    const JunitTree pass = read_junit(comparison_junit(compare(make_report(), make_report())));
    ASSERT_TRUE(pass.parsed);
    EXPECT_EQ(pass.suite_failures, 0);
    EXPECT_TRUE(pass.failed.empty());
}

TEST(Compare, TheShippedBaselinesAreValidReportsThatMatchThemselves) {
    for (const char* trace : {"default", "simple", "overload"}) {
        const std::string path =
            std::string(DM642_SOURCE_DIR) + "/traces/" + trace + "/baseline.json";
        const json b = load_report(path);
        EXPECT_EQ(b["scenario"]["name"], trace);
        EXPECT_FALSE(b.contains("host")) << path << ": baselines carry no host section";
        const Comparison c = compare_reports(b, path, b, path, CompareOptions{});
        EXPECT_EQ(c.regressions(), 0u) << path;
        EXPECT_GT(c.gated(), 20u) << path;
    }
}

}  // namespace
}  // namespace dm642
