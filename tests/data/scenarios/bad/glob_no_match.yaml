name: bad
frames:
  left_glob: 'nothing_*.png'
  right_glob: 'nothing_*.png'
