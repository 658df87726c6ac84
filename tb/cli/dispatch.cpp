// dm642tb's command line: parse, dispatch to a subcommand, and turn every error into one line
// and an exit code. main() calls it, and so does a sweep's point process, which is forked
// from the sweep without exec (tb/sweep/sweep_run.h).
#include <exception>
#include <iostream>

#include "kernels/errors.h"
#include "kernels/yaml_reader.h"
#include "tb/cli/cli_support.h"
#include "tb/cli/commands.h"

namespace dm642::cli {

int run_command_line(int argc, char** argv) {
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
                const size_t d = YamlReader::edit_distance(first, command.app->get_name());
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
    } catch (const InputError& e) {
        print_error(e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        print_error(std::string("internal error: ") + e.what());
        return kExitInternalError;
    }
}

}  // namespace dm642::cli
