name: trunc
frames:
  pairs:
    - {left: truncated.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
