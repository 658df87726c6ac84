name: bad
frames: all of them
