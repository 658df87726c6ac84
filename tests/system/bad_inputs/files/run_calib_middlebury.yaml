name: mbcal
frames:
  pairs:
    - {left: ../../../data/middlebury2001/tsukuba/imL.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
calibration: calib_mb_cam0_two_rows.txt
