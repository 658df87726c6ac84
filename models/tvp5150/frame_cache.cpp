#include "models/tvp5150/frame_cache.h"

namespace dm642 {

namespace {

void encode(const cv::Mat& image, EncodedFrame& out) {
    const bt656::Frame422 picture = fit_to_pal(image, &out.fit);
    out.bytes.resize(bt656::kLineBytes * bt656::kLinesPerFrame);
    for (int line = 1; line <= bt656::kLinesPerFrame; ++line)
        bt656::encode_line(picture, line, out.bytes.data() + (line - 1) * bt656::kLineBytes);
}

}  // namespace

const uint8_t* EncodedFrame::line(int line) const {
    return bytes.data() + static_cast<size_t>(line - 1) * bt656::kLineBytes;
}

bool EncodedFrameCache::same_image(const cv::Mat& a, const cv::Mat& b) {
    return a.data == b.data && a.rows == b.rows && a.cols == b.cols && a.step == b.step &&
           a.type() == b.type();
}

const EncodedFrame& EncodedFrameCache::get(const cv::Mat& image) {
    // A Mat over foreign memory (no refcount) cannot pin its buffer, so it is never cached.
    if (capacity_ == 0 || image.u == nullptr) {
        ++misses_;
        encode(image, uncached_);
        return uncached_;
    }
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (same_image(it->image, image)) {
            ++hits_;
            entries_.splice(entries_.begin(), entries_, it);
            return entries_.front().frame;
        }
    }
    ++misses_;
    // Encode before evicting so a throwing fit_to_pal leaves the cache as it was.
    Entry entry;
    encode(image, entry.frame);
    entry.image = image;
    if (entries_.size() >= capacity_)
        entries_.pop_back();
    entries_.push_front(std::move(entry));
    return entries_.front().frame;
}

}  // namespace dm642
