# A configuration that breaks the capture buffering: an urgent background bus master keeps
# the EMIF busy for 20 ms, so the medium-priority capture EDMA cannot drain the 5 KiB video
# port FIFOs (about 7 lines of Y, under 0.5 ms of video), and then the EDMA is disabled for
# 5 ms. FIFO overruns must be reported and the run must fail (exit code 1).
# Schema: docs/scenario-format.md.
name: overload
description: >-
  Tsukuba sequence with a 20 ms urgent EMIF write burst at t = 200 ms and the EDMA disabled
  from 400 to 405 ms; expects FIFO overruns.
frames:
  pairs:
    - {left: ../../tests/data/middlebury2001/tsukuba/imL.png,
       right: ../../tests/data/middlebury2001/tsukuba/imR.png}
  count: 25
timing:
  left: {phase_us: 0, jitter_us: 20}
  right: {phase_us: 13270, jitter_us: 20}
traffic:
  file: background.csv
  priority: urgent
faults:
  - {type: edma_disabled, at_ms: 400, duration_ms: 5}
platform:
  edma.vp_priority: medium
expect:
  budget_ms: 39
  max_overruns: 0  # the overrun check fails, so the run exits 1 as expected
  exit_code: 1
