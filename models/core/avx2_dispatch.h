// A run-time choice of an AVX2 code path: the build targets plain SSE2 so the binary runs on
// any x86-64, and a hot loop with an AVX2 body takes it where the CPU has AVX2. Tests force
// the portable path to compare the two bodies' outputs.
#pragma once

#include <atomic>

namespace dm642 {

class Avx2Dispatch {
public:
    bool use_avx2() const {
#if defined(__x86_64__) && defined(__GNUC__)
        static const bool has = __builtin_cpu_supports("avx2");
        return has && !portable_.load(std::memory_order_relaxed);
#else
        return false;
#endif
    }
    void force_portable(bool on) {
        portable_.store(on, std::memory_order_relaxed);
    }

private:
    std::atomic<bool> portable_{false};
};

}  // namespace dm642
