name: textimg
frames:
  pairs:
    - {left: text.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
