// The camera's encoded-frame cache gives the lines of a fresh fit_to_pal + encode_line for
// every image, across hits, evictions and images sharing a buffer; and the memchr timing-code
// search finds what a byte-by-byte scan finds.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "models/tvp5150/bt656.h"
#include "models/tvp5150/frame_cache.h"

namespace bt = dm642::bt656;
using dm642::EncodedFrame;
using dm642::EncodedFrameCache;

namespace {

cv::Mat noise_image(int rows, int cols, int type, unsigned seed) {
    cv::Mat m(rows, cols, type);
    cv::RNG rng(seed);
    // The full 0..255 range, so the encoder's 0/255 clamping is exercised too.
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

// The uncached reference: what the camera did before the cache existed.
std::vector<uint8_t> reference_lines(const cv::Mat& image, dm642::PalFit* fit) {
    const bt::Frame422 picture = dm642::fit_to_pal(image, fit);
    std::vector<uint8_t> out(bt::kLineBytes * bt::kLinesPerFrame);
    for (int line = 1; line <= bt::kLinesPerFrame; ++line)
        bt::encode_line(picture, line, out.data() + (line - 1) * bt::kLineBytes);
    return out;
}

void expect_same_fit(const dm642::PalFit& a, const dm642::PalFit& b) {
    EXPECT_EQ(a.source_width, b.source_width);
    EXPECT_EQ(a.source_height, b.source_height);
    EXPECT_EQ(a.scale, b.scale);
    EXPECT_EQ(a.offset_x, b.offset_x);
    EXPECT_EQ(a.offset_y, b.offset_y);
    EXPECT_EQ(a.scaled_width, b.scaled_width);
    EXPECT_EQ(a.scaled_height, b.scaled_height);
}

void expect_lines_of(const EncodedFrame& got, const cv::Mat& image) {
    dm642::PalFit fit;
    const std::vector<uint8_t> want = reference_lines(image, &fit);
    ASSERT_EQ(got.bytes.size(), want.size());
    for (int line = 1; line <= bt::kLinesPerFrame; ++line) {
        ASSERT_EQ(
            std::memcmp(got.line(line), want.data() + (line - 1) * bt::kLineBytes, bt::kLineBytes),
            0)
            << "line " << line;
    }
    expect_same_fit(got.fit, fit);
}

// Byte-by-byte scan, the search as it was before memchr.
std::vector<size_t> scan_positions(const std::vector<uint8_t>& d) {
    std::vector<size_t> out;
    for (size_t i = 0; i + 3 < d.size(); ++i) {
        if (d[i] == 0xFF && d[i + 1] == 0x00 && d[i + 2] == 0x00) {
            out.push_back(i);
            i += 3;
        }
    }
    return out;
}

}  // namespace

TEST(FrameCache, CachedLinesEqualUncachedAcrossHitsAndEvictions) {
    // Three distinct images (grey, BGR of a non-PAL size, BGRA at PAL size) cycled through a
    // cache of two, so the sequence has hits, misses and evictions.
    const std::vector<cv::Mat> images = {noise_image(288, 384, CV_8UC1, 1),
                                         noise_image(300, 400, CV_8UC3, 2),
                                         noise_image(576, 720, CV_8UC4, 3)};
    const int order[] = {0, 1, 0, 0, 2, 1, 0, 2, 2, 1};
    EncodedFrameCache cached(2);
    EncodedFrameCache uncached(0);
    for (int k : order) {
        const EncodedFrame& a = cached.get(images[k]);
        expect_lines_of(a, images[k]);
        const EncodedFrame& b = uncached.get(images[k]);
        EXPECT_EQ(a.bytes, b.bytes) << "image " << k;
        EXPECT_LE(cached.size(), 2u);
    }
    EXPECT_EQ(cached.hits() + cached.misses(), 10u);
    // LRU of two over 0 1 0 0 2 1 0 2 2 1: hits at the 3rd, 4th and 9th get.
    EXPECT_EQ(cached.hits(), 3u);
    EXPECT_EQ(uncached.hits(), 0u);
    EXPECT_EQ(uncached.size(), 0u);
}

TEST(FrameCache, ImagesSharingABufferAreDistinct) {
    const cv::Mat full = noise_image(480, 640, CV_8UC3, 4);
    // Same data pointer as `full`: a corner (smaller, same step) and a reshape (other size
    // and step).
    const cv::Mat corner = full(cv::Rect(0, 0, 320, 240));
    const cv::Mat packed = full.reshape(0, 240);  // 240 rows of 1280 pixels
    EncodedFrameCache cache;
    expect_lines_of(cache.get(full), full);
    expect_lines_of(cache.get(corner), corner);
    expect_lines_of(cache.get(packed), packed);
    expect_lines_of(cache.get(full), full);
    EXPECT_EQ(cache.hits(), 1u);
}

TEST(FrameCache, ForeignMemoryIsNeverServedStale) {
    // A Mat over a caller's buffer holds no reference, so the cache cannot know when its
    // pixels change: it must encode it every time.
    std::vector<uint8_t> pixels(320 * 240, 40);
    const cv::Mat view(240, 320, CV_8UC1, pixels.data());
    EncodedFrameCache cache;
    expect_lines_of(cache.get(view), view);
    std::fill(pixels.begin(), pixels.end(), 200);
    expect_lines_of(cache.get(view), view);
    EXPECT_EQ(cache.size(), 0u);
    EXPECT_EQ(cache.hits(), 0u);
}

TEST(FrameCache, ClearDropsEntriesSoInPlaceWritesAreSeen) {
    cv::Mat image = noise_image(288, 360, CV_8UC1, 5);
    EncodedFrameCache cache;
    expect_lines_of(cache.get(image), image);
    image.setTo(cv::Scalar(77));
    cache.clear();
    expect_lines_of(cache.get(image), image);
}

TEST(FrameCache, BadImageThrowsAndLeavesTheCacheIntact) {
    const cv::Mat good = noise_image(100, 100, CV_8UC1, 6);
    EncodedFrameCache cache(1);
    cache.get(good);
    EXPECT_THROW(cache.get(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0))), std::invalid_argument);
    EXPECT_EQ(cache.size(), 1u);
    expect_lines_of(cache.get(good), good);
    EXPECT_EQ(cache.hits(), 1u);
}

// A sweep shares its images' encodings before forking its points: every cache of the process
// then serves that very buffer without encoding it (the lines of a fresh encoding), the
// reference path (capacity 0) still encodes, and the same pixels in another buffer are
// another image.
TEST(FrameCache, SharedEncodingsServeEveryCacheOfTheProcess) {
    const cv::Mat image = noise_image(288, 384, CV_8UC3, 11);
    EncodedFrameCache::share(image);
    EncodedFrameCache::share(image);  // once per buffer
    EXPECT_EQ(EncodedFrameCache::shared_size(), 1u);
    for (int camera = 0; camera < 2; ++camera) {
        EncodedFrameCache cache;
        expect_lines_of(cache.get(image), image);
        EXPECT_EQ(cache.hits(), 1u);
        EXPECT_EQ(cache.misses(), 0u);
        EXPECT_EQ(cache.size(), 0u);  // served from the shared store, not copied into its own
        const cv::Mat copy = image.clone();
        expect_lines_of(cache.get(copy), copy);
        EXPECT_EQ(cache.misses(), 1u);
    }
    EncodedFrameCache reference(0);
    expect_lines_of(reference.get(image), image);
    EXPECT_EQ(reference.misses(), 1u);
    EncodedFrameCache::clear_shared();
    EXPECT_EQ(EncodedFrameCache::shared_size(), 0u);
    EncodedFrameCache after;
    after.get(image);
    EXPECT_EQ(after.misses(), 1u);
}

TEST(FrameCache, SharingStopsAtItsCapacity) {
    std::vector<cv::Mat> images;
    for (unsigned i = 0; i <= EncodedFrameCache::kSharedCapacity; ++i) {
        images.push_back(noise_image(16, 16, CV_8UC1, i));
        EncodedFrameCache::share(images.back());
    }
    EXPECT_EQ(EncodedFrameCache::shared_size(), EncodedFrameCache::kSharedCapacity);
    EncodedFrameCache cache;
    expect_lines_of(cache.get(images.back()), images.back());  // the one past capacity
    EXPECT_EQ(cache.misses(), 1u);
}

TEST(TimingCodeSearch, MatchesTheByteScanOnEncodedAndAdversarialStreams) {
    std::vector<std::vector<uint8_t>> streams;
    streams.push_back(reference_lines(noise_image(576, 720, CV_8UC1, 7), nullptr));
    // Runs of FF, preambles overlapping each other and the span's end, and random bytes
    // drawn from a small alphabet so FF 00 00 occurs often.
    streams.push_back({0xFF, 0xFF, 0x00, 0x00, 0x80, 0xFF, 0x00, 0x00, 0xFF, 0x00, 0x00, 0x9D});
    streams.push_back({0x00, 0xFF, 0x00, 0x00});
    streams.push_back({0xFF, 0x00, 0x00});
    streams.push_back({0xFF});
    streams.push_back({});
    std::mt19937 rng(11);
    const uint8_t alphabet[] = {0xFF, 0x00, 0x80, 0x10};
    for (int s = 0; s < 200; ++s) {
        std::vector<uint8_t> d(rng() % 64);
        for (uint8_t& b : d)
            b = alphabet[rng() % 4];
        streams.push_back(d);
    }
    size_t total = 0;
    for (const std::vector<uint8_t>& d : streams) {
        const std::vector<size_t> want = scan_positions(d);
        const std::vector<bt::TimingCode> got = bt::find_timing_codes(d.data(), d.size());
        ASSERT_EQ(got.size(), want.size());
        for (size_t k = 0; k < got.size(); ++k) {
            EXPECT_EQ(got[k].position, want[k]);
            EXPECT_EQ(got[k].xy, d[want[k] + 3]);
        }
        total += got.size();
    }
    EXPECT_GT(total, 2u * 625u);
}
