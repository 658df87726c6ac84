name: bad
frames:
  pairs:
    - {left: ../../middlebury2001/tsukuba/imL.png, right: ../../middlebury2001/tsukuba/imR.png}
  repeat: 2
traffic: {file: none.csv}
