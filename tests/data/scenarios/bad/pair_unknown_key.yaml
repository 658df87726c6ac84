name: bad
frames:
  pairs:
    - {lft: a.png, right: b.png}
