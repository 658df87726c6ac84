name: bad
name: again
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
