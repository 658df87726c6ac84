// The bad-input corpus run through the dm642tb binary (docs/reliability.md): each case is a
// command line with a malformed input, the fragment its one-line error must contain, and
// exit code 2 (DESIGN.md 5.1). Every case also checks that the error is a single line naming
// dm642tb, and that nothing was written to the case's output directory.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace dm642 {
namespace {

namespace fs = std::filesystem;

struct BadCase {
    const char* name;
    std::vector<std::string> args;  // @D = tests/data, @F = the corpus files, @O = output dir
    const char* fragment;
};

// gtest prints a parameter it cannot format as raw bytes; the name is what identifies a case.
void PrintTo(const BadCase& c, std::ostream* os) {
    *os << c.name;
}

const BadCase kCases[] = {
#include "cases.inc"
};

std::string expand(std::string arg, const fs::path& out) {
    const std::pair<std::string, std::string> keys[] = {
        {"@D", DM642_TEST_DATA},
        {"@F", std::string(DM642_SOURCE_DIR) + "/tests/system/bad_inputs/files"},
        {"@S", DM642_SOURCE_DIR},
        {"@O", out.string()}};
    for (const auto& [key, value] : keys) {
        for (size_t at = arg.find(key); at != std::string::npos;
             at = arg.find(key, at + value.size()))
            arg.replace(at, key.size(), value);
    }
    return arg;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingTheProblem) {
    const BadCase& c = GetParam();
    const fs::path out = dm642::testing::fresh_dir(c.name);
    std::vector<std::string> args;
    for (const std::string& a : c.args)
        args.push_back(expand(a, out / "result"));
    const dm642::testing::RunResult r = dm642::testing::run_dm642tb(args, c.name);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const std::string fragment = expand(c.fragment, out / "result");
    EXPECT_NE(r.err.find(fragment), std::string::npos)
        << "expected '" << fragment << "' in: " << r.err;
    EXPECT_EQ(r.err.rfind("dm642tb: ", 0), 0u) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
    // Bad input writes no output file (an empty directory may be left by `run`).
    if (fs::is_directory(out / "result")) {
        EXPECT_TRUE(fs::is_empty(out / "result")) << c.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                             return std::string(info.param.name);
                         });

// The corpus must stay at least as large as the reliability issue asks (40 beyond the
// loader's own corpus); a shrinking table is a lost check.
TEST(BadInputCorpus, HasAtLeastFortyCases) {
    EXPECT_GE(sizeof(kCases) / sizeof(kCases[0]), 40u);
}

}  // namespace
}  // namespace dm642
