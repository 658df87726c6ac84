name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
faults:
  - {type: edma_starved, at_ms: 1, duration_ms: 2, bytes: 100, priority: low}
