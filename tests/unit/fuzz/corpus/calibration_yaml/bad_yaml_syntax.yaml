# dm642 stereo calibration (docs/calibration.md)
format: dm642-stereo-calibration
version: 1
image_size: {width: 720, height: 576}
rectified: false
pixel_pitch_mm: 0.00635
rms_px: 0.287
left:
  fx: 1912.569
  fy: 2091.546
  cx: [351.5
  cy: 287.5
  distortion: [-0.116, -0.376, 0.003, 0.003, 0.0]
right:
  fx: 1912.569
  fy: 2091.546
  cx: [351.5
  cy: 287.5
  distortion: [-0.116, -0.376, 0.003, 0.003, 0.0]
rotation:
  - [1, 0, 0]
  - [0, 1, 0]
  - [0, 0, 1]
translation_mm: [-60, 0, 0]
