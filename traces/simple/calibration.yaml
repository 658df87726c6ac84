# dm642 stereo calibration (docs/calibration.md)
format: dm642-stereo-calibration
version: 1
image_size: {width: 360, height: 288}
rectified: true
left:
  fx: 686
  fy: 686
  cx: 179.75
  cy: 143.75
  distortion: [0, 0, 0, 0, 0]  # k1 k2 p1 p2 k3
right:
  fx: 686
  fy: 686
  cx: 179.75
  cy: 143.75
  distortion: [0, 0, 0, 0, 0]  # k1 k2 p1 p2 k3
rotation:  # right camera relative to left: X_right = R * X_left + T
  - [1, 0, 0]
  - [0, 1, 0]
  - [0, 0, 1]
translation_mm: [-60, 0, 0]  # baseline 60 mm
