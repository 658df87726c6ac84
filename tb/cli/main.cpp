// dm642tb: one binary, subcommands (DESIGN.md 5.1). This file only hands the command line to
// tb/cli/dispatch.cpp; the work is in tb/ and kernels/.
#include "models/core/host_allocator.h"
#include "models/core/sanitizer_stack.h"
#include "tb/cli/commands.h"

// libsystemc's own main() references sc_main, so a binary that links the kernel must define
// one. dm642tb has its own main() and `run` calls sc_start directly (one run per process), so
// this is never called; the test executables define their own (tests/support).
extern "C" int sc_main(int, char**) {
    return dm642::cli::kExitInternalError;
}

int main(int argc, char** argv) {
    // On every return, after `run`'s simulation has ended its threads (sanitizer_stack.h).
    struct RestoreAsanStackOnReturn {
        ~RestoreAsanStackOnReturn() { dm642::restore_main_stack_for_asan(); }
    } restore_asan_stack;
    dm642::keep_freed_memory_for_reuse();
    return dm642::cli::run_command_line(argc, argv);
}
