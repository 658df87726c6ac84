name: bad
frames:
  pairs:
    - {left: ../../README.md, right: ../../middlebury2001/tsukuba/imR.png}
