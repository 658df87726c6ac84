# The default scenario (DESIGN.md 5.5): the paper's complex scene at the paper's parameters.
# Schema: docs/scenario-format.md. Paths are relative to this file.
name: default
description: >-
  Middlebury Tsukuba pair as a 25-frame sequence from two free-running PAL cameras, captured
  at 360x288 after the decoder's 1/2 scaling, window 15, disparities 0..48, 39 ms budget.
frames:
  pairs:
    - {left: l.pgm,
       right: r.pgm}
  repeat: 25
timing:
  field_rate_hz: 50
  seed: 1
  # Not genlocked: the right camera starts 13.27 ms (not a whole number of fields) after the
  # left one, and both jitter by up to 20 us per frame.
  left: {phase_us: 0, jitter_us: 20}
  right: {phase_us: 13270, jitter_us: 20}
ground_truth:
  # Left-view GT in source pixels, grey / 16, 0 = unknown (tests/data/README.md section 4).
  disparity: {file: l.pgm, scale: 16}
  # The paper's ten ranging times (Table 3: DSP/BIOS on the DM642 and the general PC, ms),
  # shown beside ours in report.md; not gated.
  reference_ms:
    dsp: [39.44, 39.52, 39.07, 39.34, 39.05, 39.54, 39.17, 39.51, 39.10, 39.30]
    pc: [751.233, 751.011, 750.971, 751.145, 751.397, 751.215, 751.127, 750.921, 750.965, 751.263]
platform:
  # The paper's parameters (4.1, 2), written out although they are the defaults, so the
  # scenario states what it measures.
  algo: {window: 15, min_disparity: 0, max_disparity: 48}
  vp: {scale_half: true, capture_field: field1}
  cpu.clock_mhz: 600
expect:
  budget_ms: 39  # paper 4.2, Table 3
  max_overruns: 0
  max_drops: 0
  max_races: 0
  exit_code: 0
