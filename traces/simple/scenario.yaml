# The paper's simple scenario (4.2, Table 2): one textured board on a plain background at the
# ten distances of Table 2, rendered by `dm642tb render-simple --out traces/simple`
# (tb/scenario/simple_scene.h). Schema: docs/scenario-format.md.
name: simple
description: >-
  Textured 24 cm board at 120, 107, 91, 90, 82, 81, 75, 73, 67, 64 cm from the baseline
  midpoint; pinhole cameras 6 cm apart, f = 1372 px at 720x576 (686 px captured).
frames:
  pairs:
    - {left: left_00.png, right: right_00.png}
    - {left: left_01.png, right: right_01.png}
    - {left: left_02.png, right: right_02.png}
    - {left: left_03.png, right: right_03.png}
    - {left: left_04.png, right: right_04.png}
    - {left: left_05.png, right: right_05.png}
    - {left: left_06.png, right: right_06.png}
    - {left: left_07.png, right: right_07.png}
    - {left: left_08.png, right: right_08.png}
    - {left: left_09.png, right: right_09.png}
timing:
  left: {phase_us: 0, jitter_us: 0}
  right: {phase_us: 10000, jitter_us: 0}
calibration: calibration.yaml
ground_truth:
  distance_cm: [120, 107, 91, 90, 82, 81, 75, 73, 67, 64]
  # The paper's own measurement of each distance (Table 2, "Measured distance/(cm)"), shown
  # beside ours in report.md; not gated.
  reference_cm: [119.54, 106.50, 90.75, 89.69, 81.67, 81.18, 75.22, 73.20, 66.66, 64.31]
  # The paper measures single-point distances: the distance is the median over this captured
  # left-view rectangle [x, y, w, h] on the board, not over the whole view (whose board edges
  # match the plain background). The board's centre is at x = cx + f (B / 2) / Z = 196.9 (120 cm)
  # .. 211.9 (64 cm), y = cy = 143.75 (calibration.yaml); the board is >= 137 px wide.
  roi: [190, 134, 32, 21]
platform:
  # Table 2's own parallaxes reach 125 px at full width, 62.5 px captured: beyond the paper's
  # 0..48 search range (see README.md). The range is widened so every distance is measurable.
  algo.max_disparity: 72
expect:
  accuracy_pct: 99  # paper: "average accuracy is more than 99%"
  max_overruns: 0
  max_drops: 0
  max_races: 0
  exit_code: 0
