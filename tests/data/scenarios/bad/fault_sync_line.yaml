name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
faults:
  - {type: bt656_sync_error, camera: left, frame: 0, line: 626}
