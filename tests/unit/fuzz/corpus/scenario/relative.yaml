# Paths relative to this file (tests/unit/scenario/test_scenario.cpp: RelativePaths).
name: relative-paths
frames:
  pairs:
    - {left: l.pgm, right: r.pgm}
    - {left: r.pgm, right: l.pgm}
  count: 5
timing:
  seed: 7
  left: {phase_us: 100, jitter_us: 5}
  right: {phase_us: 2000, jitter_us: 15}
  drops: [{camera: right, frames: [1, 3]}]
calibration: c.txt
ground_truth: {distance_cm: [100, 200]}
traffic: {file: t.csv, priority: high}
faults:
  - {type: fifo_stall, port: 1, at_ms: 5, duration_ms: 2}
  - {type: edma_starved, at_ms: 10, duration_ms: 3, priority: low}
  - {type: bt656_sync_error, camera: 1, frame: 2, line: 23}
  - {type: bt656_bit_errors, camera: left, count: 10, seed: 3}
  - {type: camera_sync_loss, camera: right, at_ms: 50, duration_ms: 20}
  - {type: frame_drop, camera: left, frame: 4}
platform:
  algo:
    window: 11
  edma.vp_priority: high
expect: {budget_ms: 20, max_overruns: 2, accuracy_pct: 95, exit_code: 1}
