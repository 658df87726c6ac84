#include "tb/run/interrupt.h"

#include <systemc>

#include <csignal>
#include <vector>

namespace dm642 {

namespace {

volatile std::sig_atomic_t g_signal = 0;
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

void on_run_stop_signal(int signo) {
    g_signal = signo;
}

}  // namespace

InterruptGuard::InterruptGuard() {
    g_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_run_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &g_previous_int);
    sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptGuard::~InterruptGuard() {
    sigaction(SIGINT, &g_previous_int, nullptr);
    sigaction(SIGTERM, &g_previous_term, nullptr);
}

int InterruptGuard::signal_number() {
    return g_signal;
}

const char* InterruptGuard::signal_name() {
    switch (g_signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        default:
            return "";
    }
}

namespace {

void collect_threads(const std::vector<sc_core::sc_object*>& objects,
                     std::vector<sc_core::sc_process_handle>& threads) {
    for (sc_core::sc_object* object : objects) {
        const sc_core::sc_process_handle handle(object);
        if (handle.valid() && handle.proc_kind() != sc_core::SC_METHOD_PROC_ &&
            !handle.terminated())
            threads.push_back(handle);
        collect_threads(object->get_child_objects(), threads);
    }
}

}  // namespace

void unwind_suspended_threads() {
    // kill() must come from a process while the simulation runs: one spawned process does it
    // in a single delta cycle, which leaves simulated time where it was.
    // Without dont_initialize() a process spawned now runs in the next evaluation phase.
    sc_core::sc_spawn_options options;
    options.spawn_method();
    sc_core::sc_spawn(
        [] {
            std::vector<sc_core::sc_process_handle> threads;
            collect_threads(sc_core::sc_get_top_level_objects(), threads);
            for (sc_core::sc_process_handle& thread : threads) {
                if (!thread.terminated())
                    thread.kill();
            }
        },
        "unwind_suspended_threads", &options);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
}

}  // namespace dm642
