// What one SystemC process activation costs on this host: the floor under any model that
// spends an event per transfer (docs/performance.md "Sixteenth session: the scheduler's
// floor under the burst level"). The burst-level capture path activates SystemC processes
// several times per EDMA transfer request, so this bounds from below what that level can
// cost per TR, whatever the models do inside.
//
//   MethodNextTrigger  an SC_METHOD that re-arms itself with next_trigger(t)
//   MethodTimedEvent   an SC_METHOD sensitive to its own event, notified with a delay
//   MethodDelta        the same, notified for the next delta cycle (SC_ZERO_TIME)
//   ThreadWait         an SC_THREAD in wait(t): a coroutine switch each time
//   ThreadPingPong     two SC_THREADs handing an event to each other with a delay
//   CalendarQueue      no SystemC: push and pop of a timed entry in a std::priority_queue,
//                      what a model's own calendar of pending transfers costs per entry
//
// `build/perf/bin/bench_sc_scheduler` (a Release build with DM642_BUILD_BENCHMARKS); items/s
// is activations (or calendar entries) per second of CPU. SystemC elaborates once per
// process, so every ticker is built before the first benchmark runs and each sits idle
// until its own benchmark kicks it.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <functional>
#include <queue>
#include <systemc>
#include <utility>
#include <vector>

namespace {

// Activations per sc_start call: large enough that sc_start's own set-up does not count.
constexpr uint64_t kBatch = 20'000;
const sc_core::sc_time kPeriod(10, sc_core::SC_NS);

// Every ticker waits on `kick`, then activates `remaining` times and goes idle again.
struct Ticker : sc_core::sc_module {
    uint64_t remaining = 0;
    sc_core::sc_event kick;
    explicit Ticker(sc_core::sc_module_name name) : sc_core::sc_module(name) {}
};

struct MethodNextTrigger : Ticker {
    SC_HAS_PROCESS(MethodNextTrigger);
    explicit MethodNextTrigger(sc_core::sc_module_name name) : Ticker(name) {
        SC_METHOD(tick);
        sensitive << kick;
        dont_initialize();
    }
    void tick() {
        // Without a next_trigger the static sensitivity (kick) takes over: idle.
        if (remaining-- > 1)
            next_trigger(kPeriod);
    }
};

struct MethodOnEvent : Ticker {
    SC_HAS_PROCESS(MethodOnEvent);
    MethodOnEvent(sc_core::sc_module_name name, sc_core::sc_time delay)
        : Ticker(name), delay_(delay) {
        SC_METHOD(tick);
        sensitive << kick << self_;
        dont_initialize();
    }
    void tick() {
        if (remaining-- > 1)
            self_.notify(delay_);
    }
    sc_core::sc_time delay_;
    sc_core::sc_event self_;
};

struct ThreadWait : Ticker {
    SC_HAS_PROCESS(ThreadWait);
    explicit ThreadWait(sc_core::sc_module_name name) : Ticker(name) { SC_THREAD(run); }
    void run() {
        for (;;) {
            wait(kick);
            while (remaining-- > 1)
                wait(kPeriod);
        }
    }
};

// Two threads: each activation is one of them resuming on the other's event.
struct ThreadPingPong : Ticker {
    SC_HAS_PROCESS(ThreadPingPong);
    explicit ThreadPingPong(sc_core::sc_module_name name) : Ticker(name) {
        SC_THREAD(ping);
        SC_THREAD(pong);
    }
    void ping() {
        for (;;) {
            wait(kick);
            while (remaining > 1) {
                --remaining;
                to_pong_.notify(kPeriod);
                wait(to_ping_);
            }
            remaining = 0;
        }
    }
    void pong() {
        for (;;) {
            wait(to_pong_);
            --remaining;
            to_ping_.notify(kPeriod);
        }
    }
    sc_core::sc_event to_ping_, to_pong_;
};

std::vector<Ticker*>& tickers() {
    static std::vector<Ticker*> all;
    return all;
}

void run_ticker(benchmark::State& state, size_t index) {
    Ticker& ticker = *tickers().at(index);
    for (auto _ : state) {
        ticker.remaining = kBatch;
        ticker.kick.notify(sc_core::SC_ZERO_TIME);
        sc_core::sc_start();
        if (ticker.remaining > 1) {
            state.SkipWithError("the ticker stopped before its batch was done");
            break;
        }
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
}

void calendar_queue(benchmark::State& state) {
    using Entry = std::pair<uint64_t, uint32_t>;  // (due time in ps, transfer id)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> calendar;
    // A few transfers in flight at once, as in the capture path (two ports, three FIFOs each).
    for (uint32_t id = 0; id < 8; ++id)
        calendar.push({id * 1000u, id});
    for (auto _ : state) {
        for (uint64_t i = 0; i < kBatch; ++i) {
            const Entry next = calendar.top();
            calendar.pop();
            calendar.push({next.first + 7919, next.second});
        }
        benchmark::DoNotOptimize(calendar.top());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
}

}  // namespace

int sc_main(int argc, char** argv) {
    // Built before the first sc_start: SystemC elaborates once per process.
    const std::vector<std::pair<const char*, Ticker*>> all = {
        {"MethodNextTrigger", new MethodNextTrigger("method_next_trigger")},
        {"MethodTimedEvent", new MethodOnEvent("method_timed_event", kPeriod)},
        {"MethodDelta", new MethodOnEvent("method_delta", sc_core::SC_ZERO_TIME)},
        {"ThreadWait", new ThreadWait("thread_wait")},
        {"ThreadPingPong", new ThreadPingPong("thread_ping_pong")},
    };
    for (size_t i = 0; i < all.size(); ++i) {
        tickers().push_back(all[i].second);
        benchmark::RegisterBenchmark(all[i].first,
                                     [i](benchmark::State& state) { run_ticker(state, i); });
    }
    benchmark::RegisterBenchmark("CalendarQueue", calendar_queue);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
