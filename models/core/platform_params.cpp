// The declared parameters (DESIGN.md 5.2 names first). Each row: name, type, default, unit,
// range, description, source. "assumption:" marks values the sources did not give; their
// defaults are documented in docs/parameters.md and may be swept like any other.
#include "models/core/params.h"

namespace dm642 {

namespace {

ParamSpec num(std::string name, ParamType type, std::string def, std::string unit, double min,
              double max, std::string description, std::string source) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.default_value = std::move(def);
    s.unit = std::move(unit);
    s.min = min;
    s.max = max;
    s.description = std::move(description);
    s.source = std::move(source);
    return s;
}

ParamSpec choice(std::string name, ParamType type, std::string def, std::string unit,
                 std::vector<std::string> choices, std::string description, std::string source) {
    ParamSpec s = num(std::move(name), type, std::move(def), std::move(unit), 0, 0,
                      std::move(description), std::move(source));
    s.choices = std::move(choices);
    return s;
}

ParamSchema build_schema() {
    using T = ParamType;
    ParamSchema s;
    // --- CPU and clocks
    s.add(num("cpu.clock_mhz", T::kDouble, "600", "MHz", 1, 2000, "C64x core clock",
              "dm642-facts.md 1 (S1, S3: 600 MHz grade; 500 and 720 MHz grades exist)"));
    s.add(num("emif.clock_mhz", T::kDouble, "133", "MHz", 1, 400, "EMIF A clock (ECLKOUT)",
              "assumption: not found; EVM SDTIM PERIOD 2075 gives 15.6 us at 133 MHz (S16)"));
    s.add(choice("emif.width_bits", T::kInt, "64", "bits", {"8", "16", "32", "64"},
                 "EMIF A data bus width", "dm642-facts.md 3 (S1, S2, S6)"));
    // --- SDRAM on CE0
    s.add(num("sdram.size_mb", T::kInt, "32", "MiB", 1, 1024, "SDRAM size on CE0",
              "assumption: EVM-class board"));
    s.add(choice("sdram.banks", T::kInt, "4", "", {"2", "4"}, "SDRAM banks (SDCTL.SDBSZ)",
                 "dm642-facts.md 3 (S16 SDCTL 0x57115000)"));
    s.add(num("sdram.row_bits", T::kInt, "12", "bits", 11, 13, "row address bits (SDCTL.SDRSZ)",
              "dm642-facts.md 3 (S16)"));
    s.add(num("sdram.col_bits", T::kInt, "8", "bits", 8, 10, "column address bits (SDCTL.SDCSZ)",
              "dm642-facts.md 3 (S16)"));
    s.add(choice("sdram.cas_latency", T::kInt, "3", "ECLK cycles", {"2", "3"},
                 "CAS latency (SDEXT.TCL)", "dm642-facts.md 3 (S16 SDEXT 0x001FAF4D: TCL=1 -> 3)"));
    s.add(num("sdram.trcd", T::kInt, "2", "ECLK cycles", 1, 16, "ACTV to READ/WRITE (SDCTL.TRCD+1)",
              "dm642-facts.md 3 (S16 TRCD field 1; field+1 convention is an assumption)"));
    s.add(num("sdram.trp", T::kInt, "2", "ECLK cycles", 1, 16, "precharge to ACTV (SDCTL.TRP+1)",
              "dm642-facts.md 3 (S16 TRP field 1; field+1 convention is an assumption)"));
    s.add(num("sdram.trc", T::kInt, "6", "ECLK cycles", 1, 16, "refresh to ACTV (SDCTL.TRC+1)",
              "dm642-facts.md 3 (S16 TRC field 5; field+1 convention is an assumption)"));
    s.add(num("sdram.refresh_us", T::kDouble, "15.6", "us", 0.5, 1000,
              "auto-refresh interval (SDTIM.PERIOD / ECLK)", "dm642-facts.md 3 (S16, derived)"));
    s.add(choice("sdram.refresh_enabled", T::kBool, "true", "", {}, "auto-refresh on (SDCTL.RFEN)",
                 "dm642-facts.md 3 (S6 RFEN, S16 RFEN=1)"));
    s.add(num("emif.burst_bytes", T::kInt, "128", "bytes", 8, 4096,
              "largest SDRAM burst served as one unit (b_transport accesses are split)",
              "assumption: EDMA TC burst size not found; 128 = one L2 line"));
    s.add(choice("emif.arbitration", T::kChoice, "priority", "", {"priority", "fifo"},
                 "order of pending bursts when the bus frees up",
                 "assumption: priority queues per dm642-facts.md 4 (S6 OPT.PRI)"));
    // --- Caches
    s.add(choice("l2.cache_kb", T::kInt, "64", "KiB", {"0", "32", "64", "128", "256"},
                 "L2 cache part of the 256 KiB L2 (rest is SRAM)",
                 "dm642-facts.md 2 (S6 CACHE_L2Mode); default 64 is an assumption"));
    s.add(num("l1d.miss_cycles", T::kInt, "6", "CPU cycles", 0, 1000,
              "stall of an L1D miss served by L2 (SRAM or L2 cache hit)",
              "assumption: not found (dm642-facts.md 2)"));
    s.add(num("l2.miss_overhead_cycles", T::kInt, "8", "CPU cycles", 0, 10000,
              "L2 controller overhead of an L2 miss on top of the EMIF line-fill time",
              "assumption: not found (dm642-facts.md 2)"));
    s.add(choice("l2.sdram_cacheable", T::kBool, "true", "", {},
                 "MAR128.. bits for CE0 SDRAM (L2 caches SDRAM)",
                 "dm642-facts.md 2 (S6 MAR128); default on is an assumption"));
    // --- C64x cycle cost model (docs/models/c64x.md)
    s.add(num("c64x.call_overhead_cycles", T::kInt, "6", "CPU cycles", 0, 1000,
              "cycles of a C call and return around each kernel",
              "IMGLIB 1.03 img_pix_sat.h: 'includes 6 cycles of function call overhead' (S11)"));
    s.add(num("c64x.branch_cycles", T::kInt, "6", "CPU cycles", 1, 100,
              "branch latency (outer-loop overhead, minimum pipelined-loop length)",
              "dm642-facts.md 1: branch 5 delay slots (S7, S21)"));
    s.add(num("c64x.l2_miss_cycles", T::kInt, "0", "CPU cycles", 0, 100000,
              "stall of an L2 miss to SDRAM; 0 = derive: (sdram.trcd + sdram.cas_latency + "
              "128 / (emif.width_bits / 8)) ECLK in CPU cycles + l2.miss_overhead_cycles",
              "assumption: not found (dm642-facts.md 2); derived from the EMIF line fill"));
    s.add(choice("c64x.frame_in_l2sram", T::kBool, "false", "", {},
                 "the ranging kernels' frame buffers live in L2 SRAM (EDMA-paged) instead of "
                 "SDRAM through the L2 cache",
                 "assumption: two 360x288 images fit L2 SRAM only with l2.cache_kb=0 "
                 "(dm642-facts.md 10.6)"));
    s.add(choice("c64x.sad_method", T::kChoice, "auto", "", {"direct", "running", "auto"},
                 "SAD implementation charged: window sums per feature, running column/row sums "
                 "over every pixel, or the cheaper of the two for the frame's feature count",
                 "assumption: the paper does not say (docs/fidelity.md)"));
    // --- Video ports
    s.add(num("vp.fifo_bytes", T::kInt, "5120", "bytes", 256, 1 << 20,
              "capture FIFO per port (Y/Cb/Cr split 2:1:1)", "dm642-facts.md 5 (S12 p.47-48)"));
    s.add(num("vp.threshold_bytes", T::kInt, "360", "bytes", 8, 1 << 20,
              "Y FIFO level that raises the capture EDMA event (VCTHRLD x 8); default one "
              "scaled line",
              "dm642-facts.md 5 (S6, S12, S14 one line per event)"));
    s.add(choice("vp.scale_half", T::kBool, "true", "", {}, "hardware 1/2 scaling 720 -> 360",
                 "paper 2; dm642-facts.md 5 (S12 p.88)"));
    s.add(choice("vp.capture_field", T::kChoice, "field1", "", {"field1", "field2", "frame"},
                 "fields captured per frame (frame = field 1 then field 2)",
                 "paper 2 (one 720x288 field -> 360x288); which field is an assumption"));
    // --- Cameras (two PAL cameras, not genlocked; docs/models/tvp5150.md)
    s.add(num("camera.left_phase_us", T::kDouble, "0", "us", 0, 40000,
              "start of the left camera's first frame", "assumption: free-running camera"));
    s.add(num("camera.right_phase_us", T::kDouble, "10000", "us", 0, 40000,
              "start of the right camera's first frame",
              "assumption: free-running camera, half a field after the left one"));
    s.add(num("camera.jitter_us", T::kDouble, "0", "us", 0, 1000,
              "each frame starts late by uniform [0, jitter] after its nominal slot",
              "assumption: ideal crystal by default"));
    s.add(num("camera.jitter_seed", T::kInt, "1", "", 0, 1e9, "seed of the frame jitter",
              "testbench switch"));
    // --- EDMA
    s.add(choice("edma.vp_priority", T::kChoice, "medium", "", {"urgent", "high", "medium", "low"},
                 "transfer priority queue of the capture channels",
                 "dm642-facts.md 4 (S6 OPT.PRI; S14 example uses MEDIUM)"));
    s.add(choice("edma.enabled", T::kBool, "true", "", {}, "EDMA transfer controller enabled",
                 "testbench switch"));
    s.add(num("edma.clock_divider", T::kInt, "2", "", 1, 16,
              "EDMA/transfer-controller clock = cpu.clock_mhz / divider",
              "assumption: not found (dm642-facts.md 4); CPU/2 like the C64x L2"));
    s.add(num("edma.burst_bytes", T::kInt, "64", "bytes", 4, 65536,
              "largest TLM transaction the transfer controller issues per burst",
              "assumption: TC bus width / burst size not found (dm642-facts.md 4)"));
    s.add(num("edma.tr_latency_cycles", T::kInt, "4", "EDMA cycles", 0, 100000,
              "transfer-controller set-up from picking a request to its first read",
              "assumption: not found"));
    s.add(num("edma.burst_overhead_cycles", T::kInt, "0", "EDMA cycles", 0, 100000,
              "idle cycles the transfer controller adds after every burst",
              "assumption: not found; 0 = next burst address generation fully pipelined"));
    // --- Algorithm (paper 4.1)
    s.add(num("algo.window", T::kInt, "15", "pixels", 3, 63, "SAD window side (odd)", "paper 4.1"));
    s.add(num("algo.min_disparity", T::kInt, "0", "pixels", 0, 1024, "smallest disparity searched",
              "paper 4.1"));
    s.add(num("algo.max_disparity", T::kInt, "48", "pixels", 0, 1024, "largest disparity searched",
              "paper 4.1"));
    s.add(num("algo.gauss_size", T::kInt, "5", "pixels", 1, 31,
              "Gaussian kernel side (odd; taps Q8, docs/kernels.md)",
              "assumption: paper 3.1 gives no size; 5 covers +-2 sigma at sigma 1"));
    s.add(num("algo.gauss_sigma", T::kDouble, "1.0", "pixels", 0.1, 20,
              "Gaussian standard deviation (eq. 1)", "assumption: paper 3.1 gives no sigma"));
    s.add(num("algo.edge_threshold", T::kInt, "0", "8-dir Sobel units", 0, 1020,
              "feature threshold on the 8-direction magnitude; 0 = default rule (median "
              "clamped to [4, 12], docs/kernels.md)",
              "assumption: paper 3.2 gives no threshold"));
    // --- DSP/BIOS kernel overheads (SPRAA16D defers its numbers to a results file that was
    // not retrieved: every count is an assumption, reasoning in docs/models/dspbios.md)
    s.add(num("dspbios.hwi_entry_cycles", T::kInt, "60", "CPU cycles", 0, 100000,
              "interrupt latency + HWI dispatcher prologue",
              "assumption: pipeline refill + ~20 register saves on 2 .D units"));
    s.add(num("dspbios.hwi_exit_cycles", T::kInt, "50", "CPU cycles", 0, 100000,
              "HWI dispatcher epilogue + B IRP", "assumption: register restores + branch"));
    s.add(num("dspbios.swi_post_cycles", T::kInt, "40", "CPU cycles", 0, 100000, "SWI_post call",
              "assumption: queue insert with interrupts off"));
    s.add(num("dspbios.swi_run_cycles", T::kInt, "90", "CPU cycles", 0, 100000,
              "SWI scheduler dispatch + return per SWI run",
              "assumption: partial register save on the system stack"));
    s.add(num("dspbios.tsk_switch_cycles", T::kInt, "220", "CPU cycles", 0, 100000,
              "TSK context switch (full context save/restore)",
              "assumption: 64 GPRs + control registers on 2 .D units + ready-queue update"));
    s.add(num("dspbios.sem_cycles", T::kInt, "50", "CPU cycles", 0, 100000,
              "SEM_pend or SEM_post call (MBX = two of them)",
              "assumption: count update + queue check with interrupts off"));
    s.add(num("dspbios.clk_hwi_cycles", T::kInt, "120", "CPU cycles", 0, 100000,
              "CLK tick work in the timer HWI (ltime, PRD/timeout list)",
              "assumption: short list walk"));
    s.add(num("dspbios.clk_prd_us", T::kInt, "1000", "us", 1, 1000000,
              "CLK tick period (timer 0 interrupt)",
              "dm642-facts.md 6 (S18: default 1 ms per interrupt)"));
    // --- Checks and run control
    s.add(choice("c64x.l2_fills_via_emif", T::kBool, "true", "", {},
                 "issue each kernel's external L2 line fills through the EMIF model while it "
                 "runs (they compete with the EDMA); false: charge the idle-bus estimate",
                 "testbench switch"));
    s.add(num("c64x.l2_fill_batch", T::kInt, "4", "line fills", 1, 4096,
              "with c64x.l2_fills_via_emif: line fills a kernel issues back to back between "
              "two pieces of its computation; larger batches mean fewer scheduler switches "
              "(a faster run) but fills that claim the EMIF in longer runs ahead of the EDMA",
              "testbench switch: speed against fidelity, measured in docs/firmware.md"));
    s.add(choice("run.fidelity", T::kChoice, "burst", "", {"burst", "field"},
                 "capture-path timing: burst = every EDMA burst, FIFO level and L2 line fill "
                 "timed through the EMIF; field = each camera field moved by one EDMA transfer "
                 "when it completes, line fills charged by the idle-bus estimate, FIFO overruns "
                 "not evaluated (a faster run for sweeps that do not study the memory system)",
                 "testbench switch: speed against fidelity, measured in docs/performance.md"));
    s.add(num("budget.frame_ms", T::kDouble, "39", "ms", 0.001, 1e6,
              "ranging time budget per frame", "paper 4.2 Table 3 (about 39 ms)"));
    s.add(num("run.frames", T::kInt, "0", "frames", 0, 1000000,
              "frames to simulate; 0 = every frame of the scenario", "testbench switch"));
    s.add(choice("run.trace", T::kBool, "true", "", {},
                 "record and write timeline.json and waves.vcd (false: neither is recorded, "
                 "and stale ones in --out are removed)",
                 "testbench switch"));
    s.add(choice("run.figures", T::kBool, "true", "", {},
                 "draw the report's figures: frame_time.svg and fifo_fill.svg (gnuplot) and the "
                 "Fig. 9 PNGs (false: none is drawn, stale ones in --out are removed, and "
                 "report.md says so; dm642tb sweep sets false for its points)",
                 "testbench switch: report figures only, no simulated result depends on it"));
    s.add(choice("run.host_timing", T::kBool, "true", "", {},
                 "after the simulation, time the kernels natively on the first ranged pair: "
                 "report.json host.kernels_ms (Table 3's general-PC column) and host.speed's "
                 "kernel_ms and modelling_overhead (false: neither is measured, which saves the "
                 "8 native pipeline runs they take; dm642tb sweep sets false for its points)",
                 "testbench switch: host measurement only, no simulated result depends on it"));
    s.add(num("run.trace_ms", T::kDouble, "4000", "ms", 0, 1e9,
              "timeline.json and waves.vcd cover the first this many ms of simulated time "
              "(0 = the whole run); the recorder keeps every event in memory, so the window "
              "bounds its memory on long runs",
              "testbench switch: 4 s = 100 frames at 25 frames/s (docs/report-format.md)"));
    s.add(num("run.timeline_fill_us", T::kDouble, "1000", "us", 0, 1e6,
              "timeline.json FIFO counters: lowest and highest level per FIFO and window of "
              "this length (0 = every EDMA read's peak and trough; waves.vcd always has them)",
              "testbench switch: one DSP/BIOS CLK tick (sizes measured in docs/report-format.md)"));
    return s;
}

}  // namespace

const ParamSchema& platform_param_schema() {
    static const ParamSchema schema = build_schema();
    return schema;
}

}  // namespace dm642
