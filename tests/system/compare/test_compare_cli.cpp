// `dm642tb compare` end to end: a real regression (the default trace on a 500 MHz CPU against
// the same trace at 600 MHz, 4 frames each) exits 1 with the table and a JUnit failure, the
// reverse is an improvement and exits 0, and bad inputs exit 2 naming the file and field
// without leaving a JUnit file behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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

const std::string kDefault = std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";
const std::string kSimpleBaseline = std::string(DM642_SOURCE_DIR) + "/traces/simple/baseline.json";

// The default trace shortened to 4 frames at the given CPU clock; its report.json.
std::string run_at(const std::string& mhz) {
    const fs::path out = fresh_dir("cpu" + mhz);
    const RunResult r = run_dm642tb({"run", kDefault, "--set", "run.frames=4", "--set",
                                     "cpu.clock_mhz=" + mhz, "--out", out.string()},
                                    "run_cpu" + mhz);
    EXPECT_LE(r.exit_code, 1) << r.err;
    return (out / "report.json").string();
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

TEST(CompareCli, ASlowerCpuIsARegressionAndAFasterOneAnImprovement) {
    const std::string fast = run_at("600");
    const std::string slow = run_at("500");
    const fs::path dir = fresh_dir("cpu_compare");
    const fs::path junit = dir / "slow.xml";
    const fs::path md = dir / "slow.md";

    const RunResult worse = run_dm642tb(
        {"compare", slow, fast, "--junit", junit.string(), "--markdown", md.string()}, "slow");
    EXPECT_EQ(worse.exit_code, 1) << worse.out << worse.err;
    EXPECT_NE(worse.out.find("**Verdict: REGRESSION**"), std::string::npos) << worse.out;
    // 600/500: the CPU part of each ranging takes 20% longer.
    const size_t row = worse.out.find("| frame_time_ms.mean |");
    ASSERT_NE(row, std::string::npos) << worse.out;
    const std::string line = worse.out.substr(row, worse.out.find('\n', row) - row);
    EXPECT_NE(line.find("**REGRESSION**"), std::string::npos) << line;
    EXPECT_NE(worse.err.find("REGRESSION frame_time_ms.mean"), std::string::npos) << worse.err;
    EXPECT_NE(worse.err.find("warning: config.cpu.clock_mhz differs: baseline 600, new 500"),
              std::string::npos)
        << worse.err;
    EXPECT_EQ(slurp(md.string()), worse.out);
    const std::string xml = slurp(junit.string());
    EXPECT_NE(xml.find("name=\"frame_time_ms.mean\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("<failure type=\"regression\""), std::string::npos) << xml;

    const RunResult better = run_dm642tb({"compare", fast, slow}, "fast");
    EXPECT_NE(better.out.find("| frame_time_ms.mean |"), std::string::npos) << better.out;
    const size_t brow = better.out.find("| frame_time_ms.mean |");
    const std::string bline = better.out.substr(brow, better.out.find('\n', brow) - brow);
    EXPECT_NE(bline.find("| better |"), std::string::npos) << bline;

    // A tolerance above the slow-down lets the times pass (counts stay exact).
    const RunResult loose = run_dm642tb({"compare", slow, fast, "--tolerance", "30"}, "loose");
    const size_t lrow = loose.out.find("| frame_time_ms.mean |");
    ASSERT_NE(lrow, std::string::npos) << loose.out << loose.err;
    const std::string lline = loose.out.substr(lrow, loose.out.find('\n', lrow) - lrow);
    EXPECT_NE(lline.find("worse, within tolerance"), std::string::npos) << lline;

    // The clock differs, so a strict comparison refuses.
    const RunResult strict = run_dm642tb({"compare", slow, fast, "--strict-config"}, "strict");
    EXPECT_EQ(strict.exit_code, 2) << strict.err;
    EXPECT_NE(strict.err.find(slow + ": config.cpu.clock_mhz: 500 here, 600 in " + fast),
              std::string::npos)
        << strict.err;

    // The same report against itself, given as its --out directory.
    const RunResult same = run_dm642tb(
        {"compare", fs::path(fast).parent_path().string(), fast, "--strict-config"}, "same");
    EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
    EXPECT_NE(same.out.find("**Verdict: PASS**"), std::string::npos) << same.out;
}

TEST(CompareCli, BadInputsExit2NamingTheFileAndFieldAndWriteNoJunit) {
    const fs::path dir = fresh_dir("bad_inputs");
    const fs::path junit = dir / "out.xml";
    const fs::path broken = dir / "broken.json";
    write(broken, "{\"schema_version\": 1, \"summary\": {");
    nlohmann::json no_key = nlohmann::json::parse(slurp(kSimpleBaseline));
    no_key["summary"].erase("buffer_races");
    const fs::path missing_key = dir / "no_key.json";
    write(missing_key, no_key.dump());
    nlohmann::json v2 = nlohmann::json::parse(slurp(kSimpleBaseline));
    v2["schema_version"] = 2;
    const fs::path version = dir / "v2.json";
    write(version, v2.dump());
    const std::string default_baseline =
        std::string(DM642_SOURCE_DIR) + "/traces/default/baseline.json";

    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"compare", (dir / "nope.json").string(), kSimpleBaseline}, (dir / "nope.json").string()},
        {{"compare", broken.string(), kSimpleBaseline},
         broken.string() + ": not valid JSON: parse error at line 1"},
        {{"compare", missing_key.string(), kSimpleBaseline},
         missing_key.string() + ": summary.buffer_races: missing key"},
        {{"compare", kSimpleBaseline, version.string()},
         version.string() + ": schema_version: is 2"},
        {{"compare", kSimpleBaseline, default_baseline},
         kSimpleBaseline + ": scenario.name: \"simple\", but " + default_baseline +
             " is a report of \"default\""},
        {{"compare", kSimpleBaseline, kSimpleBaseline, "--tolerance", "-1"}, "--tolerance"},
        {{"compare", kSimpleBaseline}, "baseline"},
    };
    for (size_t i = 0; i < cases.size(); ++i) {
        std::vector<std::string> args = cases[i].args;
        args.push_back("--junit");
        args.push_back(junit.string());
        const RunResult r = run_dm642tb(args, "bad" + std::to_string(i));
        EXPECT_EQ(r.exit_code, 2) << i << ": " << r.err;
        EXPECT_NE(r.err.find(cases[i].message), std::string::npos) << i << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << i << ": " << r.err;
        EXPECT_TRUE(r.out.empty()) << i << ": " << r.out;
        EXPECT_FALSE(fs::exists(junit)) << i;
    }
}

}  // namespace
}  // namespace dm642
