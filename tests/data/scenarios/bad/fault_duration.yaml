name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
faults:
  - {type: edma_disabled, at_ms: 10, duration_ms: 0}
