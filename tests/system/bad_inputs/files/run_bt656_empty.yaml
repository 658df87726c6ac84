name: bt656-empty
frames:
  bt656: {left: bt656_empty.yuv, right: bt656_empty.yuv}
