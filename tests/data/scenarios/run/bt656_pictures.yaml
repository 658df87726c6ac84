# traces/bt656 with the pictures its captures were encoded from, through the TVP5150 model's
# encoder: the system test checks that both runs range the same (tests/system/run).
name: bt656_pictures
frames:
  pairs:
    - {left: ../../../../traces/simple/left_09.png, right: ../../../../traces/simple/right_09.png}
  repeat: 4
timing:
  left: {phase_us: 0, jitter_us: 0}
  right: {phase_us: 10000, jitter_us: 0}
calibration: ../../../../traces/simple/calibration.yaml
ground_truth:
  distance_cm: 64
platform:
  algo.max_disparity: 72
expect:
  max_overruns: 0
  max_races: 0
  exit_code: 1
