# A ground_truth.roi that does not fit the 360x288 captured field: `run` must exit 2 naming
# the field before simulating (tests/system/run/test_run_report.cpp).
name: roi_outside
frames:
  pairs:
    - {left: ../../../../traces/simple/left_00.png, right: ../../../../traces/simple/right_00.png}
calibration: ../../../../traces/simple/calibration.yaml
ground_truth:
  distance_cm: 120
  roi: [350, 134, 32, 21]
platform:
  algo.max_disparity: 72
