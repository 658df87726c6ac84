# The testbench: firmware, scenario loader, checkers, reports and the dm642tb CLI.
# Subcommands live in tb/cli/cmd_<name>.cpp; main.cpp only dispatches.
add_executable(dm642tb
    cli/main.cpp
    cli/cli_support.cpp
    cli/commands.cpp
    cli/cmd_params.cpp
)
target_link_libraries(dm642tb PRIVATE dm642_models dm642_kernels dm642_cli11 fmt::fmt)
dm642_target(dm642tb)
