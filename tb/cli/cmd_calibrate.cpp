// `dm642tb calibrate --left-glob 'DIR/left*.jpg' --right-glob 'DIR/right*.jpg' --board 9x6
// --square MM --out calib.yaml`: stereo calibration from chessboard pairs (DESIGN.md 5.1,
// docs/calibration.md). Pairs go by sorted name; pairs without a visible board are skipped and
// listed; the project YAML is written atomically.
#include <cstdio>
#include <memory>

#include "kernels/calibration.h"
#include "kernels/chessboard.h"
#include "kernels/errors.h"
#include "tb/cli/cli_support.h"

namespace dm642::cli {

namespace {

struct CalibrateOptions {
    std::string left_glob;
    std::string right_glob;
    std::string board = "9x6";
    double square_mm = 0;
    std::string out = "calib.yaml";
};

int run_calibrate(const CalibrateOptions& o) {
    ChessboardOptions options;
    options.board = parse_board_size(o.board);
    if (!(o.square_mm > 0))
        throw_input_error("", "--square", "expected a positive size in mm");
    options.square_mm = o.square_mm;
    const auto left = expand_glob(o.left_glob, "--left-glob");
    const auto right = expand_glob(o.right_glob, "--right-glob");
    const ChessboardCalibration result = calibrate_stereo_chessboard(left, right, options);
    for (const SkippedPair& s : result.skipped) {
        std::printf("skipped %s / %s: %s\n", s.left.c_str(), s.right.c_str(), s.reason.c_str());
    }
    save_calibration_yaml(result.calibration, o.out);
    const StereoCalibration& c = result.calibration;
    std::printf("pairs used: %zu of %zu\n", result.used_left.size(), left.size());
    std::printf("reprojection RMS: %.4f px (stereo; left alone %.4f, right alone %.4f)\n",
                result.rms_px, result.left_rms_px, result.right_rms_px);
    std::printf("left  f = %.3f %.3f px, c = %.3f %.3f px\n", c.left.fx, c.left.fy, c.left.cx,
                c.left.cy);
    std::printf("right f = %.3f %.3f px, c = %.3f %.3f px\n", c.right.fx, c.right.fy, c.right.cx,
                c.right.cy);
    std::printf("baseline: %.3f mm\n", c.baseline_mm());
    std::printf("wrote %s\n", o.out.c_str());
    return kExitPass;
}

}  // namespace

Command add_calibrate_command(CLI::App& app) {
    CLI::App* sub =
        app.add_subcommand("calibrate", "stereo calibration from chessboard image pairs");
    auto o = std::make_shared<CalibrateOptions>();
    sub->add_option("--left-glob", o->left_glob, "left images, shell pattern (quote it)")
        ->required();
    sub->add_option("--right-glob", o->right_glob, "right images, shell pattern (quote it)")
        ->required();
    sub->add_option("--board", o->board, "inner corners COLSxROWS")->capture_default_str();
    sub->add_option("--square", o->square_mm, "square side in mm")->required();
    sub->add_option("--out", o->out, "calibration YAML to write")->capture_default_str();
    return {sub, [o]() { return run_calibrate(*o); }};
}

}  // namespace dm642::cli
