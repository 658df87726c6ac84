// main() of every test executable: GoogleTest inside sc_elab_and_sim, with SystemC warnings
// and errors turned into test failures (the VCML harness pattern). Tests that never call
// sc_start still work; model tests call sc_start once per process.
#include <gtest/gtest.h>

#include <systemc>

#include "models/core/host_allocator.h"
#include "models/core/sanitizer_stack.h"

namespace {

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
    // The allocator policy of dm642tb, so in-process runs cost what the binary's do.
    dm642::keep_freed_memory_for_reuse();
    sc_core::sc_report_handler::set_handler(report_to_gtest);
    // Copyright banner off: tests compare output in places.
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    const int status = sc_core::sc_elab_and_sim(argc, argv);
    dm642::restore_main_stack_for_asan();
    return status;
}
