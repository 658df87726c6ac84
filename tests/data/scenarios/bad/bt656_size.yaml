name: bad
frames:
  bt656: {left: ../../calib/good.yaml, right: ../../calib/good.yaml}
