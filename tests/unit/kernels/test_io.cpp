// Image loading errors a user can act on, and atomic writers (no temporary left behind, nothing
// half-written at the target path).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/pipeline.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;

const std::string kTsukuba = std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/";

class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("dm642_io_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    void write_file(const std::string& name, const std::string& bytes) const {
        std::ofstream(path(name), std::ios::binary) << bytes;
    }
    fs::path dir_;
};

std::string load_error(const std::string& file) {
    try {
        load_grey_image(file, "left");
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

TEST_F(IoTest, ColourIsConvertedToGrey) {
    const cv::Mat grey = load_grey_image(kTsukuba + "imL.png", "left");
    EXPECT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(grey.size(), cv::Size(384, 288));
    const cv::Mat reference = cv::imread(kTsukuba + "imL.png", cv::IMREAD_GRAYSCALE);
    // libpng's own grey conversion rounds differently from cvtColor by at most one level.
    EXPECT_LE(cv::norm(grey, reference, cv::NORM_INF), 1.0);
    EXPECT_GT(cv::norm(grey, cv::NORM_L1), 0.0);
}

TEST_F(IoTest, SixteenBitIsScaledToEight) {
    cv::Mat sixteen(4, 4, CV_16UC1, cv::Scalar(257 * 200));
    cv::imwrite(path("s.png"), sixteen);
    const cv::Mat grey = load_grey_image(path("s.png"), "left");
    EXPECT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(grey.at<uchar>(2, 2), 200);
}

TEST_F(IoTest, MissingFile) {
    const std::string msg = load_error(path("nope.png"));
    EXPECT_NE(msg.find("nope.png: left: image file does not exist"), std::string::npos) << msg;
}

TEST_F(IoTest, DirectoryIsNotAnImage) {
    EXPECT_NE(load_error(dir_.string()).find("not a regular file"), std::string::npos);
}

TEST_F(IoTest, EmptyFile) {
    write_file("empty.png", "");
    EXPECT_NE(load_error(path("empty.png")).find("image file is empty"), std::string::npos);
}

TEST_F(IoTest, UndecodableFile) {
    write_file("garbage.png", "this is not an image at all");
    EXPECT_NE(load_error(path("garbage.png")).find("cannot decode image"), std::string::npos);
}

TEST_F(IoTest, UnsupportedPixelType) {
    if (!cv::haveImageWriter(".tiff"))
        GTEST_SKIP() << "no TIFF codec";
    cv::Mat f(4, 4, CV_32FC1, cv::Scalar(0.5));
    ASSERT_TRUE(cv::imwrite(path("f.tiff"), f));
    EXPECT_NE(load_error(path("f.tiff")).find("unsupported pixel type"), std::string::npos);
}

TEST_F(IoTest, SizeMismatchNamesBothFiles) {
    cv::imwrite(path("small.png"), cv::Mat(10, 12, CV_8UC1, cv::Scalar(3)));
    try {
        load_stereo_pair(kTsukuba + "imL.png", path("small.png"));
        FAIL();
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("small.png: right: image size 12x10 differs from the left image"),
                  std::string::npos)
            << msg;
        EXPECT_NE(msg.find("imL.png (384x288)"), std::string::npos) << msg;
    }
}

TEST_F(IoTest, AtomicWritersLeaveOnlyTheFinalFile) {
    cv::Mat disparity(5, 7, CV_16UC1, cv::Scalar(0));
    disparity.at<uint16_t>(2, 3) = 40000;
    write_png_atomic(path("d.png"), disparity);
    write_json_atomic(path("r.json"), nlohmann::json{{"points", 3}});
    write_text_atomic(path("t.txt"), "hello\n");
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) {
        ++files;
        EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
    }
    EXPECT_EQ(files, 3);
    const cv::Mat back = cv::imread(path("d.png"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), CV_16UC1);
    EXPECT_EQ(back.at<uint16_t>(2, 3), 40000);
    EXPECT_EQ(nlohmann::json::parse(read_text_file(path("r.json")))["points"], 3);
    EXPECT_EQ(read_text_file(path("t.txt")), "hello\n");
}

TEST_F(IoTest, UnwritableTargetIsAnInputErrorAndLeavesNothing) {
    EXPECT_THROW(write_text_atomic(path("no_such_dir/x.json"), "{}"), InputError);
    EXPECT_FALSE(fs::exists(path("no_such_dir")));
    // A directory in the way of the final name: rename fails, the temporary is cleaned up.
    fs::create_directories(path("taken"));
    fs::create_directories(path("taken/inner"));
    EXPECT_THROW(write_text_atomic(path("taken"), "{}"), InputError);
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 1);  // only "taken"
}

// Process-wide once enabled: each test here is its own process under CTest.
TEST_F(IoTest, ImageCacheGivesOwnCopiesKeyedByFileSizeAndTime) {
    const std::string file = path("c.ppm");  // uncompressed: the size depends on the pixels' count
    const cv::Mat first(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
    ASSERT_TRUE(cv::imwrite(file, first));
    const auto written = fs::last_write_time(file);
    enable_image_cache();
    cv::Mat a = read_image(file, cv::IMREAD_COLOR);
    ASSERT_EQ(cv::norm(a, first, cv::NORM_INF), 0.0);
    a.setTo(cv::Scalar(0, 0, 0));  // a caller's edits stay its own
    const cv::Mat b = read_image(file, cv::IMREAD_COLOR);
    EXPECT_EQ(cv::norm(b, first, cv::NORM_INF), 0.0);
    EXPECT_NE(b.data, a.data);

    // Other pixels of the same size under the old time: still the cached image (what makes
    // the hit visible; a file rewritten within the same clock tick keeps its time).
    const cv::Mat other(6, 8, CV_8UC3, cv::Scalar(1, 2, 3));
    ASSERT_TRUE(cv::imwrite(file, other));
    fs::last_write_time(file, written);
    EXPECT_EQ(cv::norm(read_image(file, cv::IMREAD_COLOR), first, cv::NORM_INF), 0.0);
    // Another decode mode is another entry.
    const cv::Mat grey = read_image(file, cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(grey.at<uint8_t>(0, 0), cv::imread(file, cv::IMREAD_GRAYSCALE).at<uint8_t>(0, 0));
    // A new time is decoded again.
    fs::last_write_time(file, written + std::chrono::seconds(1));
    EXPECT_EQ(cv::norm(read_image(file, cv::IMREAD_COLOR), other, cv::NORM_INF), 0.0);
    // So is a new size, even under the old time, and a file that no longer decodes is empty.
    const cv::Mat bigger(7, 9, CV_8UC3, cv::Scalar(4, 5, 6));
    ASSERT_TRUE(cv::imwrite(file, bigger));
    fs::last_write_time(file, written);
    EXPECT_EQ(cv::norm(read_image(file, cv::IMREAD_COLOR), bigger, cv::NORM_INF), 0.0);
    EXPECT_EQ(load_grey_image(file, "left").size(), bigger.size());
    std::ofstream(file, std::ios::binary | std::ios::trunc) << "not an image";
    EXPECT_TRUE(read_image(file, cv::IMREAD_COLOR).empty());
}

// What forked sweep points rely on: shared reads hand out the cached buffer itself (the
// cameras find their prepared encodings by its address), and a validated grey image is kept
// so a point's scenario check reads no file. Without the cache, every read decodes anew.
TEST_F(IoTest, SharedReadsGiveTheCachedBufferAndGreyLoadsReadTheFileOnce) {
    const std::string file = path("s.ppm");
    const cv::Mat first(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
    ASSERT_TRUE(cv::imwrite(file, first));
    const auto written = fs::last_write_time(file);
    {
        const cv::Mat a = read_image_shared(file, cv::IMREAD_COLOR);
        const cv::Mat b = read_image_shared(file, cv::IMREAD_COLOR);
        EXPECT_NE(a.data, b.data);
    }
    enable_image_cache();
    const cv::Mat a = read_image_shared(file, cv::IMREAD_COLOR);
    const cv::Mat b = read_image_shared(file, cv::IMREAD_COLOR);
    EXPECT_EQ(a.data, b.data);
    EXPECT_EQ(cv::norm(a, first, cv::NORM_INF), 0.0);
    EXPECT_NE(read_image(file, cv::IMREAD_COLOR).data, a.data);  // read_image still copies

    const cv::Mat grey = load_grey_image(file, "left");
    // Garbage of the same length under the same time: served from the cache, each call its
    // own copy. Read again, this file would be refused.
    const auto bytes = static_cast<size_t>(fs::file_size(file));
    std::ofstream(file, std::ios::binary | std::ios::trunc) << std::string(bytes, 'x');
    fs::last_write_time(file, written);
    const cv::Mat again = load_grey_image(file, "left");
    EXPECT_EQ(cv::norm(again, grey, cv::NORM_INF), 0.0);
    EXPECT_NE(again.data, grey.data);
    fs::last_write_time(file, written + std::chrono::seconds(1));
    EXPECT_THROW(load_grey_image(file, "left"), InputError);
}

TEST(DisparityPng, KittiEncodingKeepsZeroDistinctFromNone) {
    cv::Mat d(1, 7, CV_32FC1);
    d.at<float>(0, 0) = kNoDisparity;
    d.at<float>(0, 1) = 0.0f;  // a real zero disparity
    d.at<float>(0, 2) = 1.5f;
    d.at<float>(0, 3) = 13.1234f;
    d.at<float>(0, 4) = std::nanf("");
    d.at<float>(0, 5) = 300.0f;  // beyond 65535 / 256
    d.at<float>(0, 6) = 0.001f;  // rounds to 0: kept as 1
    const cv::Mat e = encode_disparity_u16(d);
    ASSERT_EQ(e.type(), CV_16UC1);
    EXPECT_EQ(e.at<uint16_t>(0, 0), 0);
    EXPECT_EQ(e.at<uint16_t>(0, 1), 1);
    EXPECT_EQ(e.at<uint16_t>(0, 2), 384);
    EXPECT_EQ(e.at<uint16_t>(0, 3), 3360);  // round(13.1234 * 256) = round(3359.59)
    EXPECT_EQ(e.at<uint16_t>(0, 4), 0);
    EXPECT_EQ(e.at<uint16_t>(0, 5), 65535);
    EXPECT_EQ(e.at<uint16_t>(0, 6), 1);
    const cv::Mat back = decode_disparity_u16(e);
    EXPECT_EQ(back.at<float>(0, 0), kNoDisparity);
    EXPECT_FLOAT_EQ(back.at<float>(0, 2), 1.5f);
    EXPECT_NEAR(back.at<float>(0, 3), 13.1234f, 0.5 / 256);
}

TEST_F(IoTest, MakeDirectories) {
    make_directories(path("a/b/c"));
    EXPECT_TRUE(fs::is_directory(path("a/b/c")));
    write_file("file", "x");
    EXPECT_THROW(make_directories(path("file/sub")), InputError);
}

}  // namespace
}  // namespace dm642
