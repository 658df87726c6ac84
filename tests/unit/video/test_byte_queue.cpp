// The capture FIFOs' byte queue against std::deque, the container it replaced, on a random
// sequence of block appends, fills and pops.
#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <vector>

#include "models/vport/byte_queue.h"

namespace {

TEST(ByteQueue, BehavesLikeADequeOfBytes) {
    std::mt19937 rng(7);
    dm642::ByteQueue queue;
    std::deque<uint8_t> reference;
    for (int step = 0; step < 20000; ++step) {
        const unsigned op = rng() % 3;
        const size_t n = rng() % 800;
        if (op == 0) {
            std::vector<uint8_t> block(n);
            for (auto& b : block)
                b = static_cast<uint8_t>(rng());
            queue.append(block.data(), block.size());
            reference.insert(reference.end(), block.begin(), block.end());
        } else if (op == 1) {
            queue.append_fill(n % 8, 0);
            reference.insert(reference.end(), n % 8, 0);
        } else {
            const size_t k = std::min(n, reference.size());
            ASSERT_EQ(queue.size(), reference.size());
            if (k > 0) {
                const std::vector<uint8_t> got(queue.front(), queue.front() + k);
                ASSERT_EQ(got, std::vector<uint8_t>(reference.begin(), reference.begin() + k));
            }
            queue.pop(k);
            reference.erase(reference.begin(), reference.begin() + static_cast<long>(k));
        }
        ASSERT_EQ(queue.size(), reference.size()) << "step " << step;
        ASSERT_EQ(queue.empty(), reference.empty());
    }
    queue.clear();
    EXPECT_TRUE(queue.empty());
}

}  // namespace
