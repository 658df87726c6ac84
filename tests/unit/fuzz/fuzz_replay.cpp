// Replays a fuzz target's seed corpus and every regression input (a crash the fuzzer once
// found) through the same LLVMFuzzerTestOneInput, in the normal build and under the asan
// preset, so a fixed finding stays fixed without clang or libFuzzer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_under(const fs::path& dir) {
    std::vector<fs::path> files;
    if (fs::is_directory(dir)) {
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.is_regular_file() && e.path().filename() != "README.md")
                files.push_back(e.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

// DM642_FUZZ_SUITE (FuzzReplay_<target>) keeps the five replay tests apart in ctest.
TEST(DM642_FUZZ_SUITE, EverySeedAndRegressionInputIsHandled) {
    const fs::path root = fs::path(DM642_SOURCE_DIR) / "tests/unit/fuzz";
    std::vector<fs::path> files = inputs_under(root / "corpus" / DM642_FUZZ_TARGET);
    const std::vector<fs::path> regressions =
        inputs_under(root / "regressions" / DM642_FUZZ_TARGET);
    files.insert(files.end(), regressions.begin(), regressions.end());
    ASSERT_FALSE(files.empty()) << "no seed inputs for " << DM642_FUZZ_TARGET;
    for (const fs::path& file : files) {
        // Named before the call: a crash ends the process, and this line says which input.
        std::cerr << "replay " << file.string() << "\n";
        std::ifstream in(file, std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                      std::istreambuf_iterator<char>());
        EXPECT_EQ(
            LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0)
            << file;
    }
}

}  // namespace
