name: gif
frames:
  pairs:
    - {left: image.gif, right: image.gif}
  repeat: 2
