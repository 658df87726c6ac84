# Buffering broken the natural way, at the default platform (EMIF 133 MHz): a long urgent EDMA
# transfer (16 MB of SDRAM-to-SDRAM copies in 40 ms from t = 200 ms, more than the transfer
# controller moves in that time) takes the TC ahead of the capture channels (queue medium),
# the video port FIFOs overrun and the run must fail (exit code 1). README.md has the
# measurements. Schema: docs/scenario-format.md.
name: starved
description: >-
  Tsukuba sequence at the paper's parameters with an urgent 16 MB EDMA transfer from 200 to
  240 ms that starves the capture EDMA; expects FIFO overruns.
frames:
  pairs:
    - {left: ../../tests/data/middlebury2001/tsukuba/imL.png,
       right: ../../tests/data/middlebury2001/tsukuba/imR.png}
  repeat: 25
timing:
  left: {phase_us: 0, jitter_us: 20}
  right: {phase_us: 13270, jitter_us: 20}
faults:
  - {type: edma_starved, at_ms: 200, duration_ms: 40, bytes: 16000000}
expect:
  budget_ms: 39
  max_overruns: 0  # the overrun check fails, so the run exits 1 as expected
  exit_code: 1
