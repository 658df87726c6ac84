# Raw BT.656 captures as the frame source: one PAL frame slot per camera, made by the
# project's own encoder from traces/simple's nearest pair (64 cm), replayed 4 times. The bytes
# go onto each camera's BT.656 wire as they are, so the video ports parse the captured
# EAV/SAV codes instead of the TVP5150 model's encoding. README.md has the generator command.
# Schema: docs/scenario-format.md.
name: bt656
description: >-
  traces/simple pair 9 (target at 64 cm) as raw BT.656 captures, 4 frames, with the simple
  scene's calibration and distance ground truth.
frames:
  bt656:
    left: [left.bt656]
    right: [right.bt656]
  repeat: 4
timing:
  left: {phase_us: 0, jitter_us: 0}
  right: {phase_us: 10000, jitter_us: 0}
calibration: ../simple/calibration.yaml
ground_truth:
  distance_cm: 64
platform:
  algo.max_disparity: 72  # as traces/simple: 64 cm is ~62.5 px captured
expect:
  max_overruns: 0
  max_races: 0
  # The budget check fails: 77.2 ms per pair at 0..72 disparities (README.md), so the run's
  # verdict is exit code 1. The distance (64.85 cm, 1.33 % off) is reported, not gated.
  exit_code: 1
