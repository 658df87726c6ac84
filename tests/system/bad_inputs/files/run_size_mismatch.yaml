name: sizes
frames:
  pairs:
    - {left: ../../../data/middlebury2001/tsukuba/imL.png, right: grey_32x32.png}
  repeat: 2
