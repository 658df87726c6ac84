name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
faults:
  - {type: camera_sync_loss, camera: left, at_ms: 1, duration: 2}
