name: unknown
frame:
  pairs:
    - {left: ../../../data/middlebury2001/tsukuba/imL.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
