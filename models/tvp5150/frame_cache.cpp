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
    for (const Entry& shared : shared_entries()) {
        if (same_image(shared.image, image)) {
            ++hits_;
            return shared.frame;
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

std::list<EncodedFrameCache::Entry>& EncodedFrameCache::shared_entries() {
    static std::list<Entry> entries;
    return entries;
}

void EncodedFrameCache::share(const cv::Mat& image) {
    std::list<Entry>& shared = shared_entries();
    if (image.empty() || image.u == nullptr || shared.size() >= kSharedCapacity)
        return;
    for (const Entry& e : shared) {
        if (same_image(e.image, image))
            return;
    }
    Entry entry;
    encode(image, entry.frame);
    entry.image = image;
    shared.push_back(std::move(entry));
}

size_t EncodedFrameCache::shared_size() {
    return shared_entries().size();
}

void EncodedFrameCache::clear_shared() {
    shared_entries().clear();
}

}  // namespace dm642
