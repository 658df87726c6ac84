// Fitting any-size camera images into the 720x576 PAL picture and mapping back.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "models/tvp5150/pal_fit.h"

TEST(PalFit, FullSizeImageIsIdentity) {
    cv::Mat img(576, 720, CV_8UC1);
    cv::randu(img, 0, 256);
    dm642::PalFit fit;
    const dm642::bt656::Frame422 f = dm642::fit_to_pal(img, &fit);
    EXPECT_EQ(fit.offset_x, 0);
    EXPECT_EQ(fit.offset_y, 0);
    EXPECT_DOUBLE_EQ(fit.scale, 1.0);
    for (int r = 0; r < 576; r += 37) {
        for (int c = 0; c < 720; c += 13)
            EXPECT_EQ(f.y[r * 720 + c], img.at<uint8_t>(r, c));
    }
    for (uint8_t v : f.cb)
        ASSERT_EQ(v, 128);
}

// 4:2:2 chroma is the rounded mean of each horizontal pair of 4:4:4 samples, (a + b + 1) / 2,
// at every position of the line: random colours, so the vector steps and the scalar tail of
// a 360-sample chroma line are both checked against the formula.
TEST(PalFit, ChromaIsTheRoundedMeanOfEachPixelPair) {
    cv::Mat img(576, 720, CV_8UC3);
    cv::randu(img, 0, 256);
    const dm642::bt656::Frame422 f = dm642::fit_to_pal(img);
    cv::Mat ycrcb;
    cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
    int mismatches = 0;
    for (int r = 0; r < 576; ++r) {
        const cv::Vec3b* row = ycrcb.ptr<cv::Vec3b>(r);
        for (int i = 0; i < 360; ++i) {
            const int cr = (row[2 * i][1] + row[2 * i + 1][1] + 1) / 2;
            const int cb = (row[2 * i][2] + row[2 * i + 1][2] + 1) / 2;
            mismatches += f.cr[r * 360 + i] != cr;
            mismatches += f.cb[r * 360 + i] != cb;
        }
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(PalFit, TsukubaIsScaledToFitAndPaddedBlack) {
    const cv::Mat img = cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png",
                                   cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty());
    ASSERT_EQ(img.cols, 384);
    ASSERT_EQ(img.rows, 288);
    dm642::PalFit fit;
    const dm642::bt656::Frame422 f = dm642::fit_to_pal(img, &fit);
    EXPECT_DOUBLE_EQ(fit.scale, 1.875);
    EXPECT_EQ(fit.scaled_width, 720);
    EXPECT_EQ(fit.scaled_height, 540);
    EXPECT_EQ(fit.offset_y, 18);
    EXPECT_EQ(f.y[0], 16);                // pad row
    EXPECT_EQ(f.y[575 * 720 + 100], 16);  // bottom pad row
    // Mapping round trip and corner correspondence.
    const cv::Point2d p = fit.to_pal({100.0, 50.0});
    const cv::Point2d q = fit.to_source(p);
    EXPECT_NEAR(q.x, 100.0, 1e-9);
    EXPECT_NEAR(q.y, 50.0, 1e-9);
    EXPECT_NEAR(fit.to_pal({-0.5, -0.5}).y, 17.5, 1e-9);  // source top edge -> first image row
    dm642::CaptureGeometry geo{1, true};
    EXPECT_EQ(geo.width(), 360);
    EXPECT_EQ(geo.to_pal({10, 20}), cv::Point2d(20, 40));
    dm642::CaptureGeometry geo2{2, false};
    EXPECT_EQ(geo2.to_pal({10, 20}), cv::Point2d(10, 41));
}

TEST(PalFit, TallImagesArePillarBoxed) {
    cv::Mat img(1000, 200, CV_8UC3, cv::Scalar(10, 200, 30));
    dm642::PalFit fit;
    const dm642::bt656::Frame422 f = dm642::fit_to_pal(img, &fit);
    EXPECT_EQ(fit.scaled_height, 576);
    EXPECT_EQ(fit.scaled_width, 115);
    EXPECT_EQ(fit.offset_x, (720 - 115) / 2);
    // Green-ish colour: chroma away from 128 inside the picture, 128 in the padding.
    const int centre = 288 * 360 + 180;
    EXPECT_NE(f.cb[centre], 128);
    EXPECT_EQ(f.cb[288 * 360 + 5], 128);
}

TEST(PalFit, RejectsUnsupportedImages) {
    EXPECT_THROW(dm642::fit_to_pal(cv::Mat()), std::invalid_argument);
    EXPECT_THROW(dm642::fit_to_pal(cv::Mat(10, 10, CV_16UC1)), std::invalid_argument);
}
