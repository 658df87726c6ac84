name: bad
frames:
  left_glob: '../../middlebury2001/tsukuba/im?.png'
  right_glob: '../../middlebury2001/tsukuba/imR.png'
