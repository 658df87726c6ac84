// Images for the kernel tests: the stereo data under tests/data (DM642_TEST_DATA, set by
// dm642_add_gtest) and seeded random images, the same on every run and machine.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <random>
#include <string>

namespace dm642::testing {

// A grey image under tests/data; a test failure (and an empty Mat) when it cannot be read.
inline cv::Mat load_test_grey(const std::string& relative_path) {
    const std::string path = std::string(DM642_TEST_DATA) + "/" + relative_path;
    cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty())
        ADD_FAILURE() << "cannot read " << path;
    return img;
}

// The left views of the three Middlebury pairs in tests/data.
inline const char* const kMiddleburyLeftViews[] = {"middlebury2001/tsukuba/imL.png",
                                                   "middlebury2001/venus/imL.png",
                                                   "middlebury2006_third/aloe/view1.png"};

// CV_8UC1, each pixel uniform in 0..max_value.
inline cv::Mat random_image(int w, int h, int max_value, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(0, max_value);
    cv::Mat m(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<uint8_t>(y, x) = static_cast<uint8_t>(dist(rng));
    return m;
}

// CV_8UC1 mask, each pixel 255 with probability `share`, else 0.
inline cv::Mat random_mask(int w, int h, double share, uint32_t seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution on(share);
    cv::Mat m(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<uint8_t>(y, x) = on(rng) ? 255 : 0;
    return m;
}

}  // namespace dm642::testing
