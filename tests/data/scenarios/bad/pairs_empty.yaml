name: bad
frames:
  pairs: []
