name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
faults:
  - {type: fifo_stall, port: 3, at_ms: 1, duration_ms: 1}
