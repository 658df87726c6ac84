// The cost model against TI's published IMGLIB cycle formulas (dm642-facts.md 9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "models/c64x/imglib_reference.h"

namespace dm642 {
namespace {

TEST(ImglibValidation, EveryReferenceCaseWithinTolerance) {
    const auto rows = imglib_validation(CostParams{});
    ASSERT_GE(rows.size(), 8u);
    for (const auto& r : rows) {
        std::printf("%-24s %-16s published %8lld predicted %8lld  %+.1f%%\n", r.kernel.c_str(),
                    r.size.c_str(), static_cast<long long>(r.published),
                    static_cast<long long>(r.predicted), 100 * r.rel_error);
        EXPECT_LE(std::fabs(r.rel_error), kValidationTolerance) << r.kernel << " " << r.size;
    }
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

int64_t ops_per_iteration(const LoopDesc& l) {
    int64_t n = 0;
    for (const auto& op : l.body)
        n += op.count;
    return n;
}

// The descriptions reproduce what TI's documentation states about each loop; these fail if a
// description drifts from it.
TEST(ImglibDescriptions, LoopStructureMatchesTheDocumentation) {
    const CostParams p;
    // S9: a 3-cycle loop per 16-pixel row.
    const KernelCost sad = predict_kernel(img_sad_16x16(), p);
    ASSERT_EQ(sad.loops.size(), 1u);
    EXPECT_EQ(sad.loops[0].ii, 3);
    EXPECT_EQ(sad.loops[0].trips, 16);
    // Header: "64 instructions that are executed in 8 cycles".
    const KernelDesc mad8 = img_mad_8x8(64, 32);
    EXPECT_EQ(ops_per_iteration(mad8.loops[0]), 64);
    EXPECT_EQ(predict_kernel(mad8, p).loops[0].ii, 8);
    // Headers: 3 cycles per 16 pixels.
    EXPECT_EQ(predict_kernel(img_pix_expand(1072), p).loops[0].ii, 3);
    EXPECT_EQ(predict_kernel(img_pix_sat(640), p).loops[0].ii, 3);
    // 15 and 18 cycles per 4 outputs.
    EXPECT_EQ(predict_kernel(img_sobel_3x3_16(128, 8), p).loops[0].ii, 15);
    EXPECT_EQ(predict_kernel(img_corr_3x3_i16_c16s(256), p).loops[0].ii, 18);
    EXPECT_EQ(predict_kernel(img_conv_3x3_i16_c16s(256), p).loops[0].ii, 18);
}

// Exact model values (derivations in docs/models/c64x.md): a change to a description or to
// the formula shows up here first.
TEST(ImglibDescriptions, PredictedCyclesAreTheDocumentedDerivations) {
    const CostParams p;
    // 6 call + 16 x 3 + (ceil(12 / 3) - 1) x 3 + 1 finishing ADD
    EXPECT_EQ(predict_kernel(img_sad_16x16(), p).cpu_cycles, 6 + 48 + 9 + 1);
    // 6 call + 8 preload + (8 sx sy + 16) + divide (16 + 5) + 2 finish
    EXPECT_EQ(predict_kernel(img_mad_8x8(4, 4), p).cpu_cycles, 6 + 8 + 128 + 16 + 21 + 2);
    // per pair of locations 8 x 8 + 8 + 6
    EXPECT_EQ(predict_kernel(img_mad_16x16(4, 4), p).cpu_cycles, 6 + 8 * 78 + 2);
    // 6 call + 1 SHRU + 3 n/16 + 6
    EXPECT_EQ(predict_kernel(img_pix_sat(640), p).cpu_cycles, 6 + 1 + 120 + 6);
}

TEST(ImglibValidation, TheCheckCanFail) {
    CostParams p;
    p.call_overhead_cycles = 100;  // a wrong call overhead must show up at small sizes
    bool any_out = false;
    for (const auto& r : imglib_validation(p))
        any_out = any_out || std::fabs(r.rel_error) > kValidationTolerance;
    EXPECT_TRUE(any_out);
}

}  // namespace
}  // namespace dm642
