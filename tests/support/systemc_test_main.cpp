// main() of every test executable: GoogleTest inside sc_elab_and_sim, with SystemC warnings
// and errors turned into test failures (the VCML harness pattern). Tests that never call
// sc_start still work; model tests call sc_start once per process.
#include <gtest/gtest.h>

#include <systemc>

#if defined(__SANITIZE_ADDRESS__)
#include <pthread.h>
#include <sanitizer/common_interface_defs.h>
#endif

namespace {

// SystemC 2.3.4 tells ASan about every coroutine switch except the one away from a thread
// that has ended (sc_cor_pkg_qt::abort), so after such a thread ASan keeps that thread's
// unmapped stack as the current one and LeakSanitizer's exit scan faults on it ("Tracer
// caught signal 11"; accellera-official/systemc#27). Back on the main stack after the
// simulation, this hands ASan the real bounds again.
void restore_main_stack_for_asan() {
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

void report_to_gtest(const sc_core::sc_report& report, const sc_core::sc_actions& actions) {
    const sc_core::sc_severity severity = report.get_severity();
    if (severity >= sc_core::SC_WARNING) {
        ADD_FAILURE() << "SystemC " << (severity == sc_core::SC_WARNING ? "warning" : "error")
                      << " " << report.get_msg_type() << ": " << report.get_msg();
    }
    if (severity == sc_core::SC_FATAL) {
        sc_core::sc_report_handler::default_handler(report, actions);
    }
}

}  // namespace

int sc_main(int, char**) {
    return RUN_ALL_TESTS();
}

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    sc_core::sc_report_handler::set_handler(report_to_gtest);
    // Copyright banner off: tests compare output in places.
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    const int status = sc_core::sc_elab_and_sim(argc, argv);
    restore_main_stack_for_asan();
    return status;
}
