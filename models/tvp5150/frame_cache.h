// The BT.656 encoding of source images, kept per distinct image. Scenarios cycle through a
// few images, and refitting + re-encoding one costs ~13 M host instructions per frame and
// camera, more than the rest of the camera path; the encoding depends only on the image, so
// a frame seen before is served from here. Plain C++ (OpenCV, no SystemC) so it is
// unit-testable.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <list>
#include <vector>

#include "models/core/huge_pages.h"
#include "models/tvp5150/pal_fit.h"

namespace dm642 {

struct EncodedFrame {
    PalFit fit;
    // 625 lines of bt656::kLineBytes, line 1 first; streamed through by the port, so on huge
    // pages where offered (models/core/huge_pages.h).
    std::vector<uint8_t, HugePageAllocator<uint8_t>> bytes;
    const uint8_t* line(int line) const;
};

class EncodedFrameCache {
public:
    // capacity 0 disables caching: every get() refits and re-encodes (the reference path).
    explicit EncodedFrameCache(size_t capacity = kDefaultCapacity) : capacity_(capacity) {}

    // ~1.08 MB per entry; eight covers the shipped traces' image cycles per camera.
    static constexpr size_t kDefaultCapacity = 8;

    // The encoding of `image` (fit_to_pal + bt656 encode). The entry is keyed on the pixel
    // buffer's address, size, step and type and holds a reference to the buffer, so the
    // address cannot be freed and reused by another image while it is cached (a Mat over
    // foreign memory, which cannot be pinned, is encoded every time). Callers that
    // write into a cached image in place must clear() first. The reference stays valid until
    // the next get() or clear().
    // After the cache's own entries, get() looks among the shared encodings (share(); a
    // reference to one of those stays valid until clear_shared(), which clear() leaves alone).
    const EncodedFrame& get(const cv::Mat& image);
    void clear() { entries_.clear(); }

    // Encodes `image` once for every cache of this process and of the processes it forks
    // afterwards (a sweep's points inherit them instead of encoding their cameras' images
    // again, docs/performance.md "Sweep throughput"). Keyed and pinned as get()'s entries, so
    // it only helps callers that pass this very buffer (kernels/io.h read_image_shared). At
    // most kSharedCapacity images are kept; past that, share() does nothing. Not thread-safe.
    static constexpr size_t kSharedCapacity = 16;
    static void share(const cv::Mat& image);
    static size_t shared_size();
    static void clear_shared();

    size_t size() const { return entries_.size(); }
    uint64_t hits() const { return hits_; }
    uint64_t misses() const { return misses_; }

private:
    struct Entry {
        cv::Mat image;  // keeps the keyed buffer alive
        EncodedFrame frame;
    };
    static bool same_image(const cv::Mat& a, const cv::Mat& b);
    static std::list<Entry>& shared_entries();

    size_t capacity_;
    std::list<Entry> entries_;  // most recently used first
    EncodedFrame uncached_;
    uint64_t hits_ = 0;
    uint64_t misses_ = 0;
};

}  // namespace dm642
