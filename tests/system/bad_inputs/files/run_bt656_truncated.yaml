name: bt656-short
frames:
  bt656: {left: bt656_short.yuv, right: bt656_short.yuv}
