name: traffic-negative_bytes
frames:
  pairs:
    - {left: ../../../data/middlebury2001/tsukuba/imL.png, right: ../../../data/middlebury2001/tsukuba/imR.png}
  repeat: 2
traffic: {file: traffic_negative_bytes.csv}
