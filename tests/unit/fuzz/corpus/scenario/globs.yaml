name: fuzz-globs
frames: {left_glob: "l*.pgm", right_glob: "r*.pgm", repeat: 3}
platform: {vp: {fifo_bytes: 2560, scale_half: false}, l2.cache_kb: 64}
