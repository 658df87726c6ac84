// Runs a test body as an SC_THREAD (the test's initiator), so it may call b_transport and
// wait(); construct it before sc_start.
#pragma once

#include <systemc>

#include <functional>
#include <utility>

namespace dm642::testing {

class ThreadRunner : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(ThreadRunner);
    ThreadRunner(sc_core::sc_module_name name, std::function<void()> body)
        : sc_core::sc_module(name), body_(std::move(body)) {
        SC_THREAD(run);
    }

private:
    void run() { body_(); }
    std::function<void()> body_;
};

}  // namespace dm642::testing
