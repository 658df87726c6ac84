#include "tb/cli/cli_support.h"

namespace dm642::cli {

Command add_params_command(CLI::App& app);
Command add_range_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);
Command add_evaluate_command(CLI::App& app);
Command add_costmodel_command(CLI::App& app);
Command add_render_simple_command(CLI::App& app);
Command add_run_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_sweep_merge_command(CLI::App& app);

std::vector<Command> add_all_commands(CLI::App& app) {
    std::vector<Command> commands;
    commands.push_back(add_params_command(app));
    commands.push_back(add_range_command(app));
    commands.push_back(add_calibrate_command(app));
    commands.push_back(add_evaluate_command(app));
    commands.push_back(add_costmodel_command(app));
    commands.push_back(add_render_simple_command(app));
    commands.push_back(add_run_command(app));
    commands.push_back(add_compare_command(app));
    commands.push_back(add_sweep_command(app));
    commands.push_back(add_sweep_merge_command(app));
    return commands;
}

}  // namespace dm642::cli
