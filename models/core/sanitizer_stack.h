// SystemC 2.3.4 tells AddressSanitizer about every coroutine switch except the one away from a
// thread that has ended (sc_cor_pkg_qt::abort: a thread that returned or was killed), so after
// such a thread ASan keeps that thread's stack as the current one. When the stack has been
// unmapped by the time the process exits, LeakSanitizer's exit scan faults on it ("Tracer
// caught signal 11", exit 134; accellera-official/systemc#27). Whether it is unmapped depends
// on the memory layout, so the crash comes and goes between runs of the same binary.
// restore_main_stack_for_asan(), called on the main stack after the simulation, hands ASan
// the real bounds again. Without ASan it does nothing.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#include <pthread.h>
#include <sanitizer/common_interface_defs.h>
#endif

namespace dm642 {

inline void restore_main_stack_for_asan() {
#if defined(__SANITIZE_ADDRESS__)
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) != 0)
        return;
    void* bottom = nullptr;
    size_t size = 0;
    if (pthread_attr_getstack(&attr, &bottom, &size) == 0) {
        __sanitizer_start_switch_fiber(nullptr, bottom, size);
        __sanitizer_finish_switch_fiber(nullptr, nullptr, nullptr);
    }
    pthread_attr_destroy(&attr);
#endif
}

}  // namespace dm642
