// The 1/2 scaler against a direct, independently written implementation of the filter
// Y'[j] = sum_k tap[k] * Y[clamp(2j + k - 2)] / 128 (rounded, clamped).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "models/vport/half_scale.h"

namespace {

std::vector<uint8_t> direct(const std::vector<uint8_t>& in) {
    const double taps[5] = {-3, 32, 70, 32, -3};
    std::vector<uint8_t> out(in.size() / 2);
    const int n = static_cast<int>(in.size());
    for (size_t j = 0; j < out.size(); ++j) {
        double acc = 0;
        for (int k = 0; k < 5; ++k) {
            int i = 2 * static_cast<int>(j) + k - 2;
            i = std::max(0, std::min(n - 1, i));
            acc += taps[k] * in[static_cast<size_t>(i)];
        }
        const double v = std::floor(acc / 128.0 + 0.5);
        out[j] = static_cast<uint8_t>(std::max(0.0, std::min(255.0, v)));
    }
    return out;
}

}  // namespace

TEST(HalfScale, TapsSumTo128) {
    int sum = 0;
    for (int t : dm642::kHalfScaleTaps)
        sum += t;
    EXPECT_EQ(sum, 128);
}

namespace {

void expect_direct_filter_on_random_and_extreme_lines() {
    std::mt19937 rng(42);
    // Lengths around the eight- (SSE2) and sixteen-output (AVX2) vector blocks too, so every
    // tail path runs.
    for (size_t n :
         {size_t{720}, size_t{360}, size_t{2}, size_t{5}, size_t{0}, size_t{17}, size_t{18},
          size_t{19}, size_t{20}, size_t{33}, size_t{34}, size_t{35}, size_t{36}, size_t{51},
          size_t{66}, size_t{67}, size_t{68}, size_t{99}, size_t{100}}) {
        for (int trial = 0; trial < 20; ++trial) {
            std::vector<uint8_t> in(n);
            for (auto& v : in) {
                const unsigned r = rng() % 4;
                v = static_cast<uint8_t>(r == 0 ? 0 : r == 1 ? 255 : rng());
            }
            std::vector<uint8_t> out(n / 2);
            dm642::half_scale_line(in.data(), in.size(), out.data());
            EXPECT_EQ(out, direct(in)) << "n=" << n << " trial " << trial;
        }
    }
}

}  // namespace

// The path the CPU picks (AVX2 where present) and the portable SSE2 one forced.
TEST(HalfScale, MatchesDirectFilterOnRandomAndExtremeLines) {
    expect_direct_filter_on_random_and_extreme_lines();
}

TEST(HalfScale, PortablePathMatchesDirectFilterToo) {
    dm642::set_half_scale_path(dm642::HalfScalePath::kPortable);
    expect_direct_filter_on_random_and_extreme_lines();
    dm642::set_half_scale_path(dm642::HalfScalePath::kAuto);
}

TEST(HalfScale, ConstantLineIsPreservedAndEdgesOvershootClamped) {
    std::vector<uint8_t> flat(720, 128), out(360);
    dm642::half_scale_line(flat.data(), flat.size(), out.data());
    for (uint8_t v : out)
        EXPECT_EQ(v, 128);
    // 0 0 255 0 0: the negative side lobes meet a peak -> 70/128*255 = 139.45 -> 139.
    std::vector<uint8_t> spike(10, 0);
    spike[4] = 255;
    std::vector<uint8_t> s(5);
    dm642::half_scale_line(spike.data(), spike.size(), s.data());
    EXPECT_EQ(s[2], 139);
    EXPECT_EQ(s[1], 0);  // -3 * 255 / 128 clamps to 0
}
