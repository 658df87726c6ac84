// Classic Sobel against cv::Sobel (bit-exact), the eight directional masks against their
// definition (ring rotation) and against cv::filter2D, and sobel_8dir on synthetic edges.
#include "kernels/sobel.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/support/test_images.h"

namespace dm642 {
namespace {

using dm642::testing::load_test_grey;
const auto& kImages = dm642::testing::kMiddleburyLeftViews;

cv::Mat random_image(int rows, int cols, uint64_t seed) {
    cv::RNG rng(seed);
    cv::Mat m(rows, cols, CV_8UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

void expect_equal_16s(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
    ASSERT_EQ(a.type(), CV_16SC1) << what;
    ASSERT_EQ(a.size(), b.size()) << what;
    EXPECT_EQ(cv::countNonZero(a != b), 0) << what;
}

void expect_classic_matches_opencv(const cv::Mat& src, const std::string& what) {
    cv::Mat gx, gy, rx, ry;
    sobel_classic(src, gx, gy);
    cv::Sobel(src, rx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REFLECT_101);
    cv::Sobel(src, ry, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REFLECT_101);
    expect_equal_16s(gx, rx, what + " gx");
    expect_equal_16s(gy, ry, what + " gy");
}

TEST(SobelClassic, BitExactWithOpenCvOnRealImages) {
    for (const char* name : kImages) {
        const cv::Mat src = load_test_grey(name);
        ASSERT_FALSE(src.empty());
        expect_classic_matches_opencv(src, name);
    }
}

TEST(SobelClassic, BitExactWithOpenCvOnRandomImages) {
    const cv::Size sizes[] = {{64, 48}, {1, 1}, {1, 7}, {9, 1}, {2, 2}, {3, 5}, {101, 33}};
    uint64_t seed = 1;
    for (const cv::Size& s : sizes) {
        const cv::Mat src = random_image(s.height, s.width, seed++);
        expect_classic_matches_opencv(src,
                                      std::to_string(s.width) + "x" + std::to_string(s.height));
    }
    // Extremes: the largest responses (+-1020) must not wrap in int16.
    cv::Mat stripes(16, 16, CV_8UC1);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            stripes.at<uint8_t>(y, x) = ((x / 2 + y / 2) % 2) ? 255 : 0;
    expect_classic_matches_opencv(stripes, "checker");
}

TEST(SobelClassic, RoiAndBadInput) {
    const cv::Mat full = random_image(50, 60, 7);
    expect_classic_matches_opencv(full(cv::Rect(5, 6, 31, 17)).clone(), "roi clone");
    cv::Mat gx, gy, rx, ry;
    const cv::Mat roi = full(cv::Rect(5, 6, 31, 17));
    sobel_classic(roi, gx, gy);
    sobel_classic(roi.clone(), rx, ry);
    EXPECT_EQ(cv::countNonZero(gx != rx), 0);
    EXPECT_THROW(sobel_classic(cv::Mat(), gx, gy), std::invalid_argument);
    EXPECT_THROW(sobel_classic(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), gx, gy),
                 std::invalid_argument);
    cv::Mat mag, dir;
    EXPECT_THROW(sobel_8dir(cv::Mat(), mag, dir), std::invalid_argument);
    EXPECT_THROW(sobel_8dir(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0)), mag, dir),
                 std::invalid_argument);
}

TEST(SobelOutputs, AliasedAndPreallocatedOutputs) {
    const cv::Mat src = random_image(23, 31, 11);
    cv::Mat rx, ry, rm, rd;
    sobel_classic(src, rx, ry);
    sobel_8dir(src, rm, rd);
    // Output == input object: the input must be read intact before it is replaced.
    cv::Mat a = src.clone(), gy;
    sobel_classic(a, a, gy);
    EXPECT_EQ(cv::countNonZero(a != rx), 0);
    EXPECT_EQ(cv::countNonZero(gy != ry), 0);
    cv::Mat b = src.clone(), mag;
    sobel_8dir(b, mag, b);  // direction has src's type and size: must not be written in place
    EXPECT_EQ(cv::countNonZero(mag != rm), 0);
    EXPECT_EQ(cv::countNonZero(b != rd), 0);
    // Preallocated outputs of the wrong size or type are replaced; of the right one, reused.
    cv::Mat gx(5, 5, CV_8UC1, cv::Scalar(1)), gy2(23, 31, CV_16SC1, cv::Scalar(9));
    const uint8_t* reused = gy2.data;
    sobel_classic(src, gx, gy2);
    EXPECT_EQ(gx.size(), src.size());
    EXPECT_EQ(gy2.data, reused);
    EXPECT_EQ(cv::countNonZero(gx != rx), 0);
    EXPECT_EQ(cv::countNonZero(gy2 != ry), 0);
    cv::Mat same;
    EXPECT_THROW(sobel_classic(src, same, same), std::invalid_argument);
    EXPECT_THROW(sobel_8dir(src, same, same), std::invalid_argument);
}

TEST(DirectionalMasks, DefinitionAndSymmetry) {
    const auto& m = directional_masks();
    // Mask 0 is the classic Gx; mask 2 responds to brightness increasing upwards, so it is
    // OpenCV's Gy (brightness increasing downwards) negated.
    const DirectionalMask gx = {{{-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1}}};
    const DirectionalMask up = {{{1, 2, 1}, {0, 0, 0}, {-1, -2, -1}}};
    const DirectionalMask m1 = {{{0, 1, 2}, {-1, 0, 1}, {-2, -1, 0}}};
    const DirectionalMask m3 = {{{2, 1, 0}, {1, 0, -1}, {0, -1, -2}}};
    EXPECT_EQ(m[0], gx);
    EXPECT_EQ(m[1], m1);
    EXPECT_EQ(m[2], up);
    EXPECT_EQ(m[3], m3);
    for (int k = 0; k < 8; ++k) {
        int sum = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(m[(k + 4) % 8][r][c], -m[k][r][c]) << k;
                sum += m[k][r][c];
            }
        EXPECT_EQ(sum, 0) << k;  // no response on flat regions
        EXPECT_EQ(m[k][1][1], 0);
    }
    // Each mask is the previous one turned by 45 degrees counter-clockwise on screen: the
    // coefficient at ring position p of mask k+1 is the one at p-1 of mask k.
    const int rr[8] = {1, 0, 0, 0, 1, 2, 2, 2};
    const int cc[8] = {2, 2, 1, 0, 0, 0, 1, 2};
    for (int k = 0; k < 8; ++k)
        for (int p = 0; p < 8; ++p)
            EXPECT_EQ(m[(k + 1) % 8][rr[p]][cc[p]], m[k][rr[(p + 7) % 8]][cc[(p + 7) % 8]]);
}

// The response of mask k computed by cv::filter2D (a correlation, as our masks are written).
cv::Mat mask_response(const cv::Mat& src, int k) {
    const auto& m = directional_masks()[k];
    cv::Mat kernel(3, 3, CV_32F);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            kernel.at<float>(r, c) = static_cast<float>(m[r][c]);
    cv::Mat resp;
    cv::filter2D(src, resp, CV_32F, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
    return resp;
}

void expect_8dir_matches_filter2d(const cv::Mat& src, const std::string& what) {
    cv::Mat mag, dir;
    sobel_8dir(src, mag, dir);
    ASSERT_EQ(mag.type(), CV_16UC1);
    ASSERT_EQ(dir.type(), CV_8UC1);
    cv::Mat resp[8];
    for (int k = 0; k < 8; ++k)
        resp[k] = mask_response(src, k);
    int64_t mismatches = 0;
    for (int y = 0; y < src.rows; ++y) {
        for (int x = 0; x < src.cols; ++x) {
            float best = resp[0].at<float>(y, x);
            int arg = 0;
            for (int k = 1; k < 8; ++k) {
                const float v = resp[k].at<float>(y, x);
                if (v > best) {
                    best = v;
                    arg = k;
                }
            }
            mismatches += mag.at<uint16_t>(y, x) != static_cast<uint16_t>(best);
            mismatches += dir.at<uint8_t>(y, x) != arg;
        }
    }
    EXPECT_EQ(mismatches, 0) << what;
}

TEST(Sobel8Dir, EqualsMaxOfEightFilter2DCorrelations) {
    uint64_t seed = 100;
    for (const cv::Size s : {cv::Size(64, 48), cv::Size(17, 3), cv::Size(1, 1), cv::Size(2, 9)}) {
        expect_8dir_matches_filter2d(random_image(s.height, s.width, seed++),
                                     "random " + std::to_string(s.width));
    }
    const cv::Mat real = load_test_grey(kImages[0]);
    ASSERT_FALSE(real.empty());
    expect_8dir_matches_filter2d(real, kImages[0]);
}

TEST(Sobel8Dir, FlatRegionsHaveZeroMagnitudeAndDirectionZero) {
    const cv::Mat flat(24, 24, CV_8UC1, cv::Scalar(93));
    cv::Mat mag, dir;
    sobel_8dir(flat, mag, dir);
    EXPECT_EQ(cv::countNonZero(mag), 0);
    EXPECT_EQ(cv::countNonZero(dir), 0);  // all eight tie at 0: the lowest index wins
}

TEST(Sobel8Dir, VerticalEdgeMagnitudeEqualsAbsSobelX) {
    // Dark left half, bright right half, plus a bright-to-dark edge further right.
    cv::Mat src(30, 40, CV_8UC1, cv::Scalar(20));
    src(cv::Rect(12, 0, 14, 30)).setTo(200);
    cv::Mat mag, dir, rx, absx;
    sobel_8dir(src, mag, dir);
    cv::Sobel(src, rx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REFLECT_101);
    rx = cv::abs(rx);
    rx.convertTo(absx, CV_16U);
    EXPECT_EQ(cv::countNonZero(mag != absx), 0);
    EXPECT_EQ(mag.at<uint16_t>(10, 12), 4 * 180);
    EXPECT_EQ(dir.at<uint8_t>(10, 12), 0);  // gradient points at +x
    EXPECT_EQ(dir.at<uint8_t>(10, 25), 4);  // bright-to-dark: gradient points at -x
}

// A half-plane step whose normal points at k*45 degrees (x right, y up on screen), dark on
// the side the normal points away from. Pixels whose centre lies within 1 px of the edge line
// must report direction k and a clearly non-zero magnitude; far away the magnitude is 0.
TEST(Sobel8Dir, StepEdgesAtEachOfTheEightOrientations) {
    const int n = 41;
    const double c = (n - 1) / 2.0;
    for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4;
        const double nx = std::cos(a), ny = std::sin(a);
        cv::Mat src(n, n, CV_8UC1);
        for (int row = 0; row < n; ++row) {
            for (int col = 0; col < n; ++col) {
                // Screen y points up, so it is minus the row offset. The 0.3 offset keeps the
                // line off the pixel centres, so no pixel is exactly on it.
                const double s = (col - c) * nx + (c - row) * ny + 0.3;
                src.at<uint8_t>(row, col) = s > 0 ? 190 : 40;
            }
        }
        cv::Mat mag, dir;
        sobel_8dir(src, mag, dir);
        int on_edge = 0;
        for (int row = 2; row < n - 2; ++row) {
            for (int col = 2; col < n - 2; ++col) {
                const double s = (col - c) * nx + (c - row) * ny + 0.3;
                if (std::abs(s) < 0.75) {
                    ++on_edge;
                    EXPECT_EQ(dir.at<uint8_t>(row, col), k)
                        << "k " << k << " at " << col << "," << row;
                    EXPECT_GE(mag.at<uint16_t>(row, col), 150) << "k " << k;
                } else if (std::abs(s) > 2.5) {
                    EXPECT_EQ(mag.at<uint16_t>(row, col), 0) << "k " << k;
                }
            }
        }
        EXPECT_GT(on_edge, 20) << "k " << k;
    }
}

}  // namespace
}  // namespace dm642
