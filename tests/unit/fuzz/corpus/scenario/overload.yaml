# A configuration that breaks the capture buffering: on an EMIF slowed to 5 MHz (40 MB/s),
# where the capture alone still fits, an urgent background bus master writing 40 MiB from
# t = 200 ms takes so much of the bus that the medium-priority capture EDMA cannot drain the
# 5 KiB video port FIFOs; later the EDMA is disabled for 5 ms. FIFO overruns must be reported
# and the run must fail (exit code 1). README.md has the measurements.
# Schema: docs/scenario-format.md.
name: overload
description: >-
  Tsukuba sequence on a 5 MHz EMIF with an urgent 40 MiB background write burst from
  t = 200 ms and the EDMA disabled from 400 to 405 ms; expects FIFO overruns.
frames:
  pairs:
    - {left: l.pgm,
       right: r.pgm}
  count: 25
timing:
  left: {phase_us: 0, jitter_us: 20}
  right: {phase_us: 13270, jitter_us: 20}
traffic:
  file: t.csv
  priority: urgent
faults:
  - {type: edma_disabled, at_ms: 400, duration_ms: 5}
platform:
  emif.clock_mhz: 5       # what-if: a slow shared memory bus (default 133)
  edma.vp_priority: medium
expect:
  budget_ms: 39
  max_overruns: 0  # the overrun check fails, so the run exits 1 as expected
  exit_code: 1
