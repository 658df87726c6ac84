// `dm642tb render-simple --out DIR`: renders the frames and calibration of traces/simple (the
// paper's Table 2 distances, tb/scenario/simple_scene.h). Deterministic, so the committed PNGs
// are exactly this command's output (tests/unit/scenario/test_simple_scene.cpp checks it).
#include <iostream>
#include <memory>
#include <string>

#include "tb/cli/cli_support.h"
#include "tb/scenario/simple_scene.h"

namespace dm642::cli {

Command add_render_simple_command(CLI::App& app) {
    CLI::App* sub =
        app.add_subcommand("render-simple", "render the frames of traces/simple (paper Table 2)");
    auto out = std::make_shared<std::string>();
    sub->add_option("--out", *out, "output folder (e.g. traces/simple)")->required();
    return {sub, [out]() {
                write_simple_trace(*out);
                std::cout << "wrote " << paper_table2_distances_cm().size()
                          << " stereo pairs and calibration.yaml to " << *out << "\n";
                return static_cast<int>(kExitPass);
            }};
}

}  // namespace dm642::cli
