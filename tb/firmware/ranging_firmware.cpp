#include "tb/firmware/ranging_firmware.h"

#include <algorithm>
#include <bitset>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "kernels/features.h"
#include "kernels/gaussian.h"
#include "kernels/matching.h"
#include "kernels/postfilter.h"
#include "kernels/sobel.h"
#include "models/board/address_map.h"
#include "models/c64x/cost_config.h"
#include "models/c64x/ranging_costs.h"
#include "models/core/params.h"
#include "models/edma/param.h"
#include "models/intc/interrupt_selector.h"

namespace dm642 {

namespace {

constexpr unsigned kEdmaCpuInt = 8;  // EDMA_INT -> INT8 (MUXL INTSEL8, its reset value)

}  // namespace

RangingFirmware::Config RangingFirmware::config_from(const dm642::Config& platform) {
    Config c;
    c.pipeline.window = static_cast<int>(platform.get_int("algo.window"));
    c.pipeline.min_disparity = static_cast<int>(platform.get_int("algo.min_disparity"));
    c.pipeline.max_disparity = static_cast<int>(platform.get_int("algo.max_disparity"));
    c.pipeline.gauss_size = static_cast<int>(platform.get_int("algo.gauss_size"));
    c.pipeline.gauss_sigma = platform.get_double("algo.gauss_sigma");
    c.pipeline.edge_threshold = static_cast<int>(platform.get_int("algo.edge_threshold"));
    c.cost = cost_params_from_config(platform);
    // run.fidelity=field charges the idle-bus estimate: through the EMIF the fills would
    // queue behind each field's single transfer (~0.2 ms of a busy bus), contention the
    // burst-level run spreads over the field; measured in docs/performance.md.
    c.field_level = platform.get_string("run.fidelity") == "field";
    c.l2_fills_via_emif = platform.get_bool("c64x.l2_fills_via_emif") && !c.field_level;
    c.fills_per_slice = static_cast<unsigned>(platform.get_int("c64x.l2_fill_batch"));
    return c;
}

RangingFirmware::RangingFirmware(Board& board, const dm642::Config& platform, const Config& fw,
                                 std::optional<RectifiedGeometry> geometry, ResultSink sink)
    : board_(board), fw_(fw), geometry_(geometry), sink_(std::move(sink)) {
    CaptureLayout layout;
    layout.ports = kCameras;
    layout.buffers = fw_.ring_buffers;
    layout.sdram_address = fw_.sdram_address;
    plan_ = plan_capture(platform, layout);
    channel_camera_.fill(-1);
    for (const CaptureFifoPlan& f : plan_.fifos)
        channel_camera_.at(f.channel) = static_cast<int>(f.port);

    Os& os = board_.os();
    field_ready_ = &os.create_semaphore("field_ready", 0);
    isr_ = &os.bind_hwi(kEdmaCpuInt, "edma_isr", [this](TaskContext& c) { isr_body(c); });
    task_ = &os.create_task("ranging", fw_.task_priority, [this](TaskContext& c) {
        init(c);
        task_body(c);
    });
    // A probe, not firmware: it sees every EDMA transfer request, which is how a write into a
    // buffer the task owns is caught at the moment it lands.
    board_.edma().add_tr_observer([this](const EdmaTrRecord& r) { on_tr(r); });
}

void RangingFirmware::init(TaskContext& ctx) {
    auto w32 = [&](uint64_t address, uint32_t value) {
        init_bus_errors_ += ctx.write32(address, value) != tlm::TLM_OK_RESPONSE;
    };
    // The interrupt selector: EDMA_INT onto INT8. It is the reset MUXL, written anyway so the
    // firmware does not depend on what ran before it (as CSL's IRQ_map does).
    w32(InterruptSelector::kBase + InterruptSelector::kMuxlOffset, InterruptSelector::kMuxlReset);
    // Rings first, then the channel entries, then the ports, then enable: no event may find a
    // half-written PaRAM.
    for (const auto& [entry, value] : plan_.param_writes) {
        EdmaParam v = value;
        init_bus_errors_ +=
            ctx.transport(tlm::TLM_WRITE_COMMAND, kEdmaParamBase + edma_entry_offset(entry), &v,
                          sizeof v) != tlm::TLM_OK_RESPONSE;
    }
    const uint64_t mask = plan_.channel_mask;
    w32(kEdmaParamBase + edma_reg::kCiprl, static_cast<uint32_t>(mask));  // clear stale codes
    w32(kEdmaParamBase + edma_reg::kCiprh, static_cast<uint32_t>(mask >> 32));
    w32(kEdmaParamBase + edma_reg::kCierl, static_cast<uint32_t>(mask));
    w32(kEdmaParamBase + edma_reg::kCierh, static_cast<uint32_t>(mask >> 32));
    w32(kEdmaParamBase + edma_reg::kEerl, static_cast<uint32_t>(mask));
    w32(kEdmaParamBase + edma_reg::kEerh, static_cast<uint32_t>(mask >> 32));
    for (unsigned p = 0; p < kCameras; ++p) {
        const uint64_t base = kVideoPortMap[p].reg_base;
        w32(base + vp::kVcathrld, plan_.vp_setup.vcathrld);
        w32(base + vp::kVcaevtct, plan_.vp_setup.vcaevtct);
        w32(base + vp::kVpie, plan_.vp_setup.vpie);
        w32(base + vp::kVcactl, plan_.vp_setup.vcactl);
    }
    init_done_ = true;
}

void RangingFirmware::isr_body(TaskContext& ctx) {
    tlm::tlm_response_status s1 = tlm::TLM_OK_RESPONSE;
    tlm::tlm_response_status s2 = tlm::TLM_OK_RESPONSE;
    const uint32_t lo = ctx.read32(kEdmaParamBase + edma_reg::kCiprl, &s1);
    const uint32_t hi = ctx.read32(kEdmaParamBase + edma_reg::kCiprh, &s2);
    isr_bus_errors_ += (s1 != tlm::TLM_OK_RESPONSE) + (s2 != tlm::TLM_OK_RESPONSE);
    const uint64_t cipr = ((uint64_t{hi} << 32) | lo) & plan_.channel_mask;
    // Write-1-to-clear only the codes this ISR handles.
    if (static_cast<uint32_t>(cipr) != 0)
        isr_bus_errors_ += ctx.write32(kEdmaParamBase + edma_reg::kCiprl,
                                       static_cast<uint32_t>(cipr)) != tlm::TLM_OK_RESPONSE;
    if ((cipr >> 32) != 0)
        isr_bus_errors_ += ctx.write32(kEdmaParamBase + edma_reg::kCiprh,
                                       static_cast<uint32_t>(cipr >> 32)) != tlm::TLM_OK_RESPONSE;
    ctx.consume(fw_.isr_body_cycles);
    for (unsigned ch = 0; ch < 64; ++ch) {
        if ((cipr >> ch) & 1u)
            ++completions_[ch];
    }
    // A camera's field is complete when all three of its FIFOs (Y, Cb, Cr) finished it.
    for (unsigned p = 0; p < kCameras; ++p) {
        uint64_t done = ~uint64_t{0};
        for (const CaptureFifoPlan& f : plan_.fifos) {
            if (f.port == p)
                done = std::min(done, completions_[f.channel]);
        }
        while (fields_done_[p] < done) {
            ++fields_done_[p];
            ctx.sem_post(*field_ready_);
        }
    }
}

bool RangingFirmware::owned_while_field_arrived(unsigned camera, unsigned slot) const {
    // At field level a field is written in one TR at its end; on the hardware its bytes reach
    // the buffer from its first line on, so a pair released meanwhile was overwritten in use.
    if (!fw_.field_level)
        return false;
    const std::vector<sc_core::sc_time>& starts = board_.vport(camera).stats().field_start_times;
    if (starts.empty())
        return false;
    const sc_core::sc_time from = starts.back();
    for (auto it = ownership_.rbegin(); it != ownership_.rend() && it->end > from; ++it) {
        if (it->camera == camera && it->buffer == slot)
            return true;
    }
    return false;
}

void RangingFirmware::on_tr(const EdmaTrRecord& r) {
    if (r.channel >= 64 || channel_camera_[r.channel] < 0 || r.error)
        return;
    const auto cam = static_cast<unsigned>(channel_camera_[r.channel]);
    // The linked ring moves on one slot per completed field, so the TR's destination slot is
    // the channel's completed-field count modulo the ring (the capture plan's order).
    const CaptureFifoPlan* fifo = nullptr;
    for (const CaptureFifoPlan& f : plan_.fifos) {
        if (f.channel == r.channel)
            fifo = &f;
    }
    const uint64_t field = probe_fields_[r.channel];
    const auto slot = static_cast<unsigned>(field % fifo->buffers.size());
    if (owned_[cam] == static_cast<int>(slot) ||
        (r.final && owned_while_field_arrived(cam, slot))) {
        const BufferRace race{cam, slot, r.channel, r.end_time};
        ++race_count_;
        if (races_.size() < kKeptRaces)
            races_.push_back(race);
        for (const auto& observer : race_observers_)
            observer(race);
    }
    if (!r.final)
        return;
    ++probe_fields_[r.channel];
    uint64_t done = ~uint64_t{0};
    for (const CaptureFifoPlan& f : plan_.fifos) {
        if (f.port == cam)
            done = std::min(done, probe_fields_[f.channel]);
    }
    while (field_time_[cam].size() < done)
        field_time_[cam].push_back(r.end_time);
}

uint64_t RangingFirmware::hwi_cycles() const {
    uint64_t sum = 0;
    for (const auto& t : board_.os().threads()) {
        if (t->kind() == ContextKind::kHwi)
            sum += t->stats().total_cycles();
    }
    return sum;
}

void RangingFirmware::task_body(TaskContext& ctx) {
    for (;;) {
        ctx.sem_pend(*field_ready_);
        // The ISR updates the counts; read them with interrupts off, as on the DSP.
        const bool enabled = ctx.hwi_disable();
        const uint64_t pairs = std::min(fields_done_[0], fields_done_[1]);
        ctx.hwi_restore(enabled);
        if (pairs <= next_pair_)
            continue;  // only one camera has a new field
        // The newest complete pair; any older complete pairs are dropped.
        const uint64_t pair = pairs - 1;
        const uint64_t dropped = pair - next_pair_;
        dropped_ += dropped;
        next_pair_ = pair + 1;
        range_pair(ctx, pair, dropped);
    }
}

cv::Mat RangingFirmware::read_field(TaskContext& ctx, unsigned camera, unsigned buffer) {
    const CaptureFifoPlan& y = plan_.fifos.at(camera * kComponents);  // Y FIFO of the port
    const int rows = static_cast<int>(y.events_per_field);
    const int cols = static_cast<int>(y.block_bytes);
    const uint32_t address = y.buffers.at(buffer);
    cv::Mat m(rows, cols, CV_8UC1);
    // SDRAM sits behind the L2 cache, which grants no DMI to external memory (its fills must
    // be timed), so the bytes come through the Bus decode to the EMIF's storage as a debug
    // read: no simulated time, the kernel's cost model charges the streaming instead.
    if (const uint8_t* src = ctx.dmi_pointer(address, y.field_bytes, false)) {
        std::memcpy(m.data, src, y.field_bytes);
    } else {
        ++debug_reads_;
        tlm::tlm_response_status status = tlm::TLM_INCOMPLETE_RESPONSE;
        const unsigned got = board_.debug_read(address, m.data, y.field_bytes, &status);
        read_errors_ += got != y.field_bytes || status != tlm::TLM_OK_RESPONSE;
    }
    return m;
}

const std::optional<RangingKernelCost>& RangingFirmware::kernel_cost(const PipelineWorkload& work,
                                                                     const char* kernel) {
    CostKey key{kernel,
                {work.width, work.height, work.gauss_taps, work.window, work.disparities,
                 work.feature_pixels, work.right_feature_pixels, work.left_searches,
                 work.right_searches, work.left_matches, work.right_matches,
                 work.confidence_regions, work.valid_after_confidence, work.valid_after_lr}};
    static_assert(sizeof(PipelineWorkload) == 5 * sizeof(int) + 4 + 9 * sizeof(int64_t),
                  "a PipelineWorkload field is missing from the cost cache's key");
    const auto found = cost_cache_.find(key);
    if (found != cost_cache_.end())
        return found->second;
    return cost_cache_
        .emplace(std::move(key), predict_ranging_kernel(work, fw_.pipeline, fw_.cost, kernel))
        .first->second;
}

void RangingFirmware::charge(TaskContext& ctx, const PipelineWorkload& work, const char* kernel,
                             FrameResult& result) {
    const std::optional<RangingKernelCost>& k = kernel_cost(work, kernel);
    if (!k)
        throw std::logic_error(std::string("ranging firmware: no cost for kernel ") + kernel);
    const MemCost& mem = k->cost.mem;
    KernelCycles charged{kernel, k->cost.cpu_cycles, k->cost.stall_cycles, k->cost.stall_cycles, 0};
    ctx.set_activity(kernel);
    if (!fw_.l2_fills_via_emif || mem.l2_misses <= 0) {
        ctx.consume(static_cast<uint64_t>(k->cost.cpu_cycles),
                    static_cast<uint64_t>(k->cost.stall_cycles));
    } else {
        // The kernel's instructions and L1D stalls come from the cost model; its external line
        // fills are real EMIF reads issued while it runs, slice by slice, so they queue with
        // the capture EDMA and background traffic at the EMIF in simulated-time order.
        const uint64_t per_slice = std::max(1u, fw_.fills_per_slice);
        const uint64_t slices = (static_cast<uint64_t>(mem.l2_misses) + per_slice - 1) / per_slice;
        // Slice i's share of a total is t(i+1)/slices - ti/slices (floors): the quotient plus
        // one whenever the remainders' running sum wraps. Stepped without a division per
        // slice (203 000 slices in 25 default frames, three totals each).
        struct EvenSplit {
            uint64_t quotient, remainder, parts, carry = 0;
            EvenSplit(int64_t total, uint64_t n)
                : quotient(static_cast<uint64_t>(total) / n),
                  remainder(static_cast<uint64_t>(total) % n),
                  parts(n) {}
            uint64_t next() {
                carry += remainder;
                if (carry < parts)
                    return quotient;
                carry -= parts;
                return quotient + 1;
            }
        };
        EvenSplit l1d_split(mem.l1d_stall_cycles, slices);
        EvenSplit cpu_split(k->cost.cpu_cycles, slices);
        EvenSplit fill_split(mem.l2_misses, slices);
        // Slice i's fill stall and slice i+1's computation run back to back with nothing in
        // between, so they share one wait: the fills are still issued at the end of each
        // slice's computation, as with one wait per part, at a third of the scheduler cost.
        //
        // Slices that end before any other process has anything to do are not waited for one
        // by one (the run-ahead): their cycles are kept and spent in the next wait, and their
        // fills go out with the slice's end as the TLM delay, so the EMIF serves them at the
        // same instants and in the same bus state as after a wait. Nothing else runs in
        // between by construction (sc_time_to_pending_activity), so no interrupt can land
        // inside them; only the scheduler's switches are saved.
        charged.stall_cycles = 0;
        const LineFillWindow window = line_fill_window(result);
        const ClockDomain& cpu = board_.cpu_clock();
        uint64_t fill_stall = 0;
        uint64_t ahead_cpu = 0;  // cycles of slices run ahead, not yet waited for
        uint64_t ahead_stall = 0;
        // The CPU cycle the kept cycles count from (time stands still while running ahead),
        // and the instant of the next pending activity, which fills cannot move: both are
        // taken again only after a wait.
        uint64_t base_cycle = cpu.next_cycle_at_or_after(ctx.now());
        std::optional<sc_core::sc_time> horizon;
        for (uint64_t i = 0; i < slices; ++i) {
            const uint64_t l1d = l1d_split.next();
            const uint64_t cpu_cycles = cpu_split.next();
            bool ran_ahead = false;
            if (fw_.run_ahead && board_.cpu().current() == &ctx.thread().exec()) {
                const uint64_t ahead = ahead_cpu + ahead_stall + fill_stall + cpu_cycles + l1d;
                const sc_core::sc_time slice_end = cpu.time_of_cycle(base_cycle + ahead);
                if (!horizon) {
                    horizon = std::min(ctx.now() + sc_core::sc_time_to_pending_activity(),
                                       run_ahead_until_);
                }
                ran_ahead = slice_end < *horizon;
            }
            if (ran_ahead) {
                ahead_cpu += cpu_cycles;
                ahead_stall += fill_stall + l1d;
            } else {
                ctx.consume({CycleSpan{ahead_stall, CycleKind::kStall},
                             CycleSpan{ahead_cpu, CycleKind::kCpu},
                             CycleSpan{fill_stall, CycleKind::kStall},
                             CycleSpan{cpu_cycles, CycleKind::kCpu},
                             CycleSpan{l1d, CycleKind::kStall}});
                ahead_cpu = ahead_stall = 0;
                base_cycle = cpu.next_cycle_at_or_after(ctx.now());
                horizon.reset();
            }
            const uint64_t fills = fill_split.next();
            fill_stall = issue_line_fills(ctx, fills, window,
                                          cpu.time_of_cycle(base_cycle + ahead_cpu + ahead_stall));
            charged.stall_cycles += static_cast<int64_t>(l1d + fill_stall);
            charged.line_fills += static_cast<int64_t>(fills);
        }
        ctx.consume({CycleSpan{ahead_stall, CycleKind::kStall},
                     CycleSpan{ahead_cpu, CycleKind::kCpu},
                     CycleSpan{fill_stall, CycleKind::kStall}});
    }
    ctx.set_activity("");
    result.charged_cycles += charged.cpu_cycles + charged.stall_cycles;
    result.kernels.push_back(std::move(charged));
}

RangingFirmware::LineFillWindow RangingFirmware::line_fill_window(const FrameResult& pair) const {
    // Lines walk the owned pair's Y buffers, left then right, in address order (the streaming
    // pattern the cost model assumed), so the SDRAM sees the row hits and misses of a real
    // sequential read.
    LineFillWindow window;
    uint32_t field_bytes = 0;
    for (const CaptureFifoPlan& f : plan_.fifos) {
        if (f.component == 0 && f.port < kCameras) {
            window.base[f.port] = f.buffers.at(pair.buffer[f.port]);
            field_bytes = f.field_bytes;
        }
    }
    window.lines_per_field = std::max<uint64_t>(1, field_bytes / kLineFillBytes);
    return window;
}

uint64_t RangingFirmware::issue_line_fills(TaskContext& ctx, uint64_t count,
                                           const LineFillWindow& window,
                                           const sc_core::sc_time& at) {
    const uint64_t lines_per_field = window.lines_per_field;
    // Back-to-back fills of adjacent lines go out as one read: the EMIF splits an access at
    // burst boundaries and serves the chunks back to back, exactly as it serves the separate
    // fills (each arriving at the previous one's end), as long as every line boundary is a
    // burst boundary. Otherwise each line is its own read.
    const uint32_t burst = board_.emif().config().burst_bytes;
    const bool lines_merge = burst != 0 && kLineFillBytes % burst == 0;
    const sc_core::sc_time now = ctx.now();
    sc_core::sc_time delay = at - now;
    uint64_t run_address = 0;
    uint64_t run_lines = 0;
    auto flush = [&] {
        if (run_lines == 0)
            return;
        const auto bytes = static_cast<unsigned>(run_lines * kLineFillBytes);
        const auto status = board_.time_line_fill(run_address, bytes, delay);
        fill_errors_ += status != tlm::TLM_OK_RESPONSE ? run_lines : 0;
        run_lines = 0;
    };
    // The cursor walks the pair's lines, camera 0's then camera 1's, and wraps. It is kept
    // below the pair's line count (fixed for the run, as the capture plan is), so a call
    // splits it without a division (count is a slice's few fills; the divisions showed in
    // the profile). The lines of one camera's field are adjacent, so the walk goes a segment
    // (up to the field's end) at a time rather than a line at a time (820 000 fills in 25
    // default frames).
    const uint64_t lines_per_pair = kCameras * lines_per_field;
    if (fill_cursor_ >= lines_per_pair)
        fill_cursor_ %= lines_per_pair;
    uint64_t camera = 0;
    uint64_t line = fill_cursor_;
    while (line >= lines_per_field) {
        line -= lines_per_field;
        ++camera;
    }
    fill_cursor_ += count;
    if (fill_cursor_ >= lines_per_pair)
        fill_cursor_ %= lines_per_pair;
    for (uint64_t remaining = count; remaining > 0;) {
        const uint64_t lines = std::min(remaining, lines_per_field - line);
        const uint64_t address = window.base[camera] + line * kLineFillBytes;
        if (lines_merge && address % kLineFillBytes == 0) {
            // One read, joined to the previous segment's if it ends where this one starts.
            if (run_lines == 0 || address != run_address + run_lines * kLineFillBytes) {
                flush();
                run_address = address;
            }
            run_lines += lines;
        } else {
            flush();
            for (uint64_t k = 0; k < lines; ++k) {  // each line its own read
                run_address = address + k * kLineFillBytes;
                run_lines = 1;
                flush();
            }
        }
        remaining -= lines;
        line += lines;
        if (line == lines_per_field) {
            line = 0;
            camera = camera + 1 == kCameras ? 0 : camera + 1;
        }
    }
    flush();
    const ClockDomain& cpu = board_.cpu_clock();
    const uint64_t wait = cpu.next_cycle_at_or_after(now + delay) - cpu.next_cycle_at_or_after(at);
    return wait + count * static_cast<uint64_t>(fw_.cost.l2_miss_overhead_cycles);
}

void RangingFirmware::range_pair(TaskContext& ctx, uint64_t pair, uint64_t dropped) {
    FrameResult res;
    res.index = published_;
    res.dropped_before = dropped;
    for (unsigned p = 0; p < kCameras; ++p) {
        res.field[p] = pair;
        res.buffer[p] = static_cast<unsigned>(pair % fw_.ring_buffers);
        res.capture_time[p] = pair < field_time_[p].size() ? field_time_[p][pair] : ctx.now();
        owned_[p] = static_cast<int>(res.buffer[p]);
    }
    const sc_core::sc_time owned_from = ctx.now();

    const uint32_t h0 = ctx.clk_gethtime();
    res.start_time = ctx.now();
    const uint64_t hwi0 = hwi_cycles();

    const PipelineParams& params = fw_.pipeline;
    const cv::Mat left = read_field(ctx, 0, res.buffer[0]);
    const cv::Mat right = read_field(ctx, 1, res.buffer[1]);
    validate_pipeline_params(params, left.cols, left.rows);

    // Each kernel runs natively (zero simulated time) and is then charged the cycles the C64x
    // model predicts for what it processed, so the ISR can preempt it mid-kernel.
    PipelineWorkload work;
    work.width = left.cols;
    work.height = left.rows;
    work.window = params.window;
    work.disparities = params.max_disparity - params.min_disparity + 1;
    const GaussianKernel kernel = make_gaussian_kernel(params.gauss_size, params.gauss_sigma);
    work.gauss_taps = static_cast<int>(kernel.taps.size());
    // Host CPU of the native code between two charges; the charge itself lets the rest of
    // the platform run, which is not the kernels' cost.
    const auto& host_clock = fw_.host_cpu_clock;
    double kernels_since = host_clock ? host_clock() : 0.0;
    double pair_kernel_s = 0;
    auto stage = [&](const char* name) {
        if (host_clock)
            pair_kernel_s += host_clock() - kernels_since;
        charge(ctx, work, name, res);
        if (host_clock)
            kernels_since = host_clock();
    };

    cv::Mat left_g, right_g;
    gaussian_blur(left, left_g, kernel);
    gaussian_blur(right, right_g, kernel);
    stage("gaussian");

    cv::Mat left_m, right_m;
    pipeline_prefilter(left_g, params, left_m);
    pipeline_prefilter(right_g, params, right_m);
    stage("prefilter");

    cv::Mat magnitude, direction;
    sobel_8dir(left_g, magnitude, direction);
    stage("sobel");

    cv::Mat features;
    work.feature_pixels =
        select_features(magnitude, pipeline_edge_threshold(magnitude, params), features);
    stage("features");

    // One native sweep gives both references (as run_pipeline does); the right reference is
    // charged later, as match_right, where the firmware runs it.
    const MatchParams match = pipeline_match_params(params);
    const cv::Mat mask = params.dense ? cv::Mat() : features;
    const bool lr = params.lr_max_diff >= 0;
    cv::Mat raw, right_disp;
    MatchStats right_stats;
    const MatchStats left_stats =
        lr ? match_sad_both(left_m, right_m, mask, match, raw, right_disp, &right_stats)
           : match_sad(left_m, right_m, mask, match, MatchReference::kLeft, raw);
    work.left_searches = left_stats.searches;
    work.left_matches = left_stats.matches;
    stage("match_left");

    cv::Mat after_conf;
    if (params.confidence_threshold < 0) {
        after_conf = raw;
        work.valid_after_confidence = left_stats.matches;
    } else {
        const ConfidenceStats conf =
            confidence_filter(left_g, raw, pipeline_confidence_params(params), after_conf);
        work.confidence_regions = conf.regions;
        work.valid_after_confidence = conf.survivors;
        stage("confidence");
    }

    cv::Mat disparity;
    if (lr) {
        stage("lr_lookup");
        work.right_searches = right_stats.searches;
        work.right_matches = right_stats.matches;
        stage("match_right");
        const LeftRightStats lrs =
            left_right_filter(after_conf, right_disp, params.lr_max_diff, disparity);
        work.valid_after_lr = lrs.survivors;
        stage("left_right");
    } else {
        disparity = after_conf;
        work.valid_after_lr = work.valid_after_confidence;
    }

    if (geometry_) {
        const cv::Rect view(0, 0, disparity.cols, disparity.rows);
        const cv::Rect roi = fw_.distance_roi.empty() ? view : (fw_.distance_roi & view);
        const RangeEstimate range = median_distance(disparity, *geometry_, roi);
        res.has_distance = range.has_distance;
        res.distance_mm = range.distance_mm;
    }
    stage("triangulation");

    host_kernel_cpu_s_ += pair_kernel_s;
    if (published_ == 0)
        host_first_pair_kernel_cpu_s_ = pair_kernel_s;
    const uint32_t h1 = ctx.clk_gethtime();
    res.end_time = ctx.now();
    res.preempted_cycles = hwi_cycles() - hwi0;
    res.htime_ticks = h1 - h0;
    res.ranging_ms = static_cast<double>(res.htime_ticks) / ctx.clk_countspms();
    res.features = work.feature_pixels;
    res.valid_points = work.valid_after_lr;
    const bool keep_stages = res.index < fw_.keep_stage_frames;
    if (fw_.keep_maps || keep_stages) {
        res.disparity = disparity.clone();
        res.left = left;
    }
    if (keep_stages) {
        // Fresh Mats of this frame: no copy needed, nothing writes them after this point.
        res.raw_disparity = raw;
        res.after_confidence = after_conf;
        res.right = right;
    }

    // The pair is released once the result is computed: from here the EDMA may refill it.
    for (unsigned p = 0; p < kCameras; ++p) {
        ownership_.push_back({p, res.buffer[p], owned_from, ctx.now()});
        owned_[p] = -1;
    }
    ++published_;
    if (sink_)
        sink_(res);
}

}  // namespace dm642
