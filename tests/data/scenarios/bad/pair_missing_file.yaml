name: bad
frames:
  pairs:
    - {left: nothere.png, right: ../../middlebury2001/tsukuba/imR.png}
