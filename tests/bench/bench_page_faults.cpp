// What a first touch of fresh memory costs on the host (docs/performance.md, "Ninth session"):
// a short run's fixed cost is mostly page faults, and on the paravirtualised VMs we measure on
// each costs 10-15 us of CPU. Per 4 KiB page, three ways:
//   FirstTouch           fresh anonymous memory, one write per page (one fault each)
//   FirstTouchHugePages  the same, 2 MiB aligned and madvise(MADV_HUGEPAGE) (THP "madvise")
//   WarmTouch            memory already mapped (what a reused heap block costs)
// `build/perf/bin/bench_page_faults` (a Release build with DM642_BUILD_BENCHMARKS); items/s in
// the output is pages per second of CPU.
#include <benchmark/benchmark.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <memory>

namespace {

constexpr size_t kBytes = size_t{64} << 20;
constexpr size_t kHugePage = size_t{2} << 20;

size_t page_size() {
    return static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

// A mapping of kBytes starting on a huge-page boundary (over-allocated, then trimmed).
struct AlignedMapping {
    char* raw = nullptr;
    char* data = nullptr;
    explicit AlignedMapping(bool huge) {
        void* p = mmap(nullptr, kBytes + kHugePage, PROT_READ | PROT_WRITE,
                       MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED)
            return;
        raw = static_cast<char*>(p);
        data = reinterpret_cast<char*>((reinterpret_cast<uintptr_t>(raw) + kHugePage - 1) &
                                       ~(kHugePage - 1));
        if (huge)
            madvise(data, kBytes, MADV_HUGEPAGE);
    }
    ~AlignedMapping() {
        if (raw != nullptr)
            munmap(raw, kBytes + kHugePage);
    }
    AlignedMapping(const AlignedMapping&) = delete;
    AlignedMapping& operator=(const AlignedMapping&) = delete;
};

void touch_every_page(char* data) {
    const size_t page = page_size();
    for (size_t i = 0; i < kBytes; i += page)
        data[i] = 1;
    benchmark::ClobberMemory();
}

void first_touch(benchmark::State& state, bool huge) {
    for (auto _ : state) {
        state.PauseTiming();
        auto map = std::make_unique<AlignedMapping>(huge);
        state.ResumeTiming();
        if (map->data == nullptr) {
            state.SkipWithError("mmap failed");
            break;
        }
        touch_every_page(map->data);
        state.PauseTiming();  // the unmap is not the fault's cost
        map.reset();
        state.ResumeTiming();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * (kBytes / page_size())));
}

void BM_FirstTouch(benchmark::State& state) {
    first_touch(state, false);
}
BENCHMARK(BM_FirstTouch)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_FirstTouchHugePages(benchmark::State& state) {
    first_touch(state, true);
}
BENCHMARK(BM_FirstTouchHugePages)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_WarmTouch(benchmark::State& state) {
    AlignedMapping map(false);
    if (map.data == nullptr) {
        state.SkipWithError("mmap failed");
        return;
    }
    touch_every_page(map.data);
    for (auto _ : state)
        touch_every_page(map.data);
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * (kBytes / page_size())));
}
BENCHMARK(BM_WarmTouch)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
