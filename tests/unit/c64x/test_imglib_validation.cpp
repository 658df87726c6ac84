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
