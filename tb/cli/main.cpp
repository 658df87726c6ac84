// dm642tb: one binary, subcommands (DESIGN.md 5.1). This file only parses and dispatches; the
// work is in tb/ and kernels/, and every error becomes one line and an exit code.
#include <exception>
#include <iostream>

#include "kernels/errors.h"
#include "kernels/yaml_reader.h"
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
    using namespace dm642::cli;
    // On every return, after `run`'s simulation has ended its threads (sanitizer_stack.h).
    struct RestoreAsanStackOnReturn {
        ~RestoreAsanStackOnReturn() { dm642::restore_main_stack_for_asan(); }
    } restore_asan_stack;
    dm642::keep_freed_memory_for_reuse();
    CLI::App app{"dm642tb - virtual DM642 stereo range-finding testbench"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "dm642tb 0.1.0");
    std::vector<Command> commands = add_all_commands(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11 words a misspelt subcommand as "A subcommand is required"; name it instead.
        const std::string first = argc > 1 ? argv[1] : "";
        if (!first.empty() && first[0] != '-' && app.get_subcommands().empty()) {
            std::string best;
            size_t best_distance = std::string::npos;
            for (const Command& command : commands) {
                const size_t d = dm642::YamlReader::edit_distance(first, command.app->get_name());
                if (d < best_distance) {
                    best_distance = d;
                    best = command.app->get_name();
                }
            }
            print_error("unknown subcommand '" + first + "'; did you mean '" + best +
                        "'? (see dm642tb --help)");
            return kExitBadInput;
        }
        print_error(std::string(e.what()) + " (see dm642tb --help)");
        return kExitBadInput;
    }
    try {
        for (Command& command : commands) {
            if (command.app->parsed())
                return command.run();
        }
        print_error("no subcommand given (see dm642tb --help)");
        return kExitBadInput;
    } catch (const dm642::InputError& e) {
        print_error(e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        print_error(std::string("internal error: ") + e.what());
        return kExitInternalError;
    }
}
