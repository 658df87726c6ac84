// SIGINT and SIGTERM during `dm642tb run` (docs/reliability.md): the handler only records the
// signal, which is all a handler may safely do; the run polls it between bounded sc_start
// slices, stops simulating, and writes complete reports of what finished, marked interrupted.
#pragma once

#include <cstdint>

namespace dm642 {

class InterruptGuard {
public:
    // Installs the handlers with SA_RESETHAND, so a second Ctrl-C kills the process as usual
    // (a user who does not want to wait for the reports still can).
    InterruptGuard();
    // Restores the handlers that were there before.
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    // The signal number received since construction, 0 while none.
    static int signal_number();
    // "SIGINT", "SIGTERM" or "" (none).
    static const char* signal_name();
};

// Kills every SystemC thread process that has not ended, so each suspended stack unwinds and
// its locals are destroyed. An interrupted run stops its threads mid-kernel: their frames hold
// images and vectors on coroutine stacks that LeakSanitizer cannot see, and the objects the
// threads work on are destroyed at the end of the run while those frames still point at them.
// Call between sc_start calls, before the models go out of scope.
void unwind_suspended_threads();

}  // namespace dm642
