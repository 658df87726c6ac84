# Every fault type on the default scene, 6 frames (tests/system/run/test_run_faults.cpp).
# Windows fall where the ports capture: VP0 field 1 is active 41.5..60, 81.5..100, ... ms,
# VP1 (13.27 ms later) 54.8..73.3, 94.8..113.3, 134.8..153.3, ... ms.
name: faults
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  count: 6
timing:
  left: {phase_us: 0, jitter_us: 0}
  right: {phase_us: 13270, jitter_us: 0}
faults:
  - {type: fifo_stall, port: 0, at_ms: 90, duration_ms: 2}
  - {type: bt656_sync_error, camera: left, frame: 3, line: 100}
  - {type: camera_sync_loss, camera: right, at_ms: 140, duration_ms: 5}
  - {type: frame_drop, camera: left, frame: 4}
  - {type: edma_starved, at_ms: 100, duration_ms: 4, bytes: 4000000}
  - {type: edma_disabled, at_ms: 210, duration_ms: 3}
  - {type: bt656_bit_errors, camera: right, count: 200, seed: 5}
  - {type: edma_starved, at_ms: 60, duration_ms: 2, priority: low}
expect:
  max_overruns: 0
  exit_code: 1
