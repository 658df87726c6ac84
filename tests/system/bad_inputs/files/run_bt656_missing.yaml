name: bt656-missing
frames:
  bt656: {left: no_such_capture.yuv, right: bt656_short.yuv}
