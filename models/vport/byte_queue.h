// A FIFO of bytes in one contiguous buffer: appends and removals from the front by the block,
// and the bytes of a burst readable in place through front(). The video port's capture FIFOs
// move a line or a burst at a time. (Against the std::deque<uint8_t> it replaced, callgrind
// showed almost no gain: libstdc++ copies deque segments in blocks too; the gain is the one
// contiguous pointer.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dm642 {

class ByteQueue {
public:
    size_t size() const { return buf_.size() - head_; }
    bool empty() const { return size() == 0; }
    const uint8_t* front() const { return buf_.data() + head_; }

    void append(const uint8_t* bytes, size_t n) {
        make_room(n);
        buf_.insert(buf_.end(), bytes, bytes + n);
    }
    void append_fill(size_t n, uint8_t value) {
        make_room(n);
        buf_.insert(buf_.end(), n, value);
    }
    // Removes the n oldest bytes (n <= size()).
    void pop(size_t n) {
        head_ += n;
        if (head_ == buf_.size())
            clear();
    }
    void clear() {
        buf_.clear();
        head_ = 0;
    }

private:
    // Drops the consumed front before growing, so the buffer stays about the queue's size.
    void make_room(size_t n) {
        if (head_ > 0 && buf_.size() + n > buf_.capacity()) {
            const size_t live = size();
            std::memmove(buf_.data(), buf_.data() + head_, live);
            buf_.resize(live);
            head_ = 0;
        }
    }

    std::vector<uint8_t> buf_;
    size_t head_ = 0;
};

}  // namespace dm642
