name: exp
frames:
  pairs:
    - {left: ../../../data/middlebury2001/tsukuba/imL.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
expect:
  max_overruns: -1
