// C64x EDMA2 channel controller + transfer controller, and the QDMA, of the DM642.
//
// Channel controller: 64 channels, event n -> channel n. A synchronisation event (VP FIFO
// threshold, timer, ESR write, chained completion) is latched in ER; when the channel is
// enabled (EER, or the event was forced by ESR / a chain) and its priority queue has room
// (PQAR), the controller turns one sync event's worth of the channel's PaRAM entry into a
// transfer request (TR), updates the entry (counts, addresses, or the LINK reload) and queues
// the TR on queue OPT.PRI (0 urgent .. 3 low). Register map and bit fields: TI CSL
// csl_edmahal.h for CHIP_DM642 (dm642-facts.md S6); see docs/models/edma.md.
//
// Transfer controller: one SC_THREAD that is idle on an event, and otherwise serves the front
// TR of the highest-priority non-empty queue one burst at a time: one TLM read of up to
// edma.burst_bytes into an internal buffer, then one TLM write, both carrying a
// MasterIdExtension {kEdma (kQdma for QDMA), queue, channel}; it waits for the annotated
// delay and arbitrates again, so a long low-priority TR delays an urgent one by at most one
// burst. At the end of a TR the completion code is posted to CIPR (TCINT on the final TR,
// ATCINT on intermediate ones), which pulses EDMA_INT when enabled in CIER and chains to the
// channel of that code when its CCER bit is set.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "models/core/clock.h"
#include "models/core/event_line.h"
#include "models/core/master_id.h"
#include "models/core/peripheral.h"
#include "models/core/register.h"
#include "models/edma/param.h"

namespace dm642 {

class Config;

struct EdmaConfig {
    // EDMA/TC clock. The C64x EDMA clock is not in the sources reached: assumption CPU/2
    // (edma.clock_divider).
    uint64_t clock_hz = 300'000'000;
    // Largest TLM transaction the TC issues per burst (edma.burst_bytes; assumption).
    uint32_t burst_bytes = 64;
    // TC cycles from picking a new TR to issuing its first read (edma.tr_latency_cycles).
    uint32_t tr_latency_cycles = 4;
    // TC cycles added after every burst (edma.burst_overhead_cycles).
    uint32_t burst_overhead_cycles = 0;
    // edma.enabled: when false, events are latched in ER (and counted as missed when one is
    // already pending) but no TR is ever submitted.
    bool enabled = true;
    // run.fidelity=field: a TR that continues the channel's last queued, not yet started TR
    // (same source, destination right after it, neither the transfer's final TR) joins it,
    // and the TC moves a whole TR in one read and one write. The video port then raises a
    // field's sync events together, and each field goes out as one transfer.
    bool merge_requests = false;
    // Bursts whose end comes strictly before any other process has something to do are not
    // waited for one by one (the run-ahead, as the firmware's line-fill slices): the TC keeps
    // the time and issues the next burst with it as the TLM delay, so every target sees the
    // same instants and state as after a wait. A simulation speed-up, not a DM642 property;
    // false waits per burst (tests compare the two).
    bool run_ahead = true;

    // Reads cpu.clock_mhz, edma.clock_divider, edma.burst_bytes, edma.tr_latency_cycles,
    // edma.burst_overhead_cycles, edma.enabled, run.fidelity.
    static EdmaConfig from_config(const Config& config);
};

// Register offsets from kEdmaParamBase (csl_edmahal.h _EDMA_*_ADDR - 0x01A00000).
namespace edma_reg {
constexpr uint32_t kEprh = 0xFF9C;
constexpr uint32_t kCiprh = 0xFFA4;
constexpr uint32_t kCierh = 0xFFA8;
constexpr uint32_t kCcerh = 0xFFAC;
constexpr uint32_t kErh = 0xFFB0;
constexpr uint32_t kEerh = 0xFFB4;
constexpr uint32_t kEcrh = 0xFFB8;
constexpr uint32_t kEsrh = 0xFFBC;
constexpr uint32_t kPqar0 = 0xFFC0;  // PQAR1..3 at +4, +8, +0xC
constexpr uint32_t kEprl = 0xFFDC;
constexpr uint32_t kPqsr = 0xFFE0;
constexpr uint32_t kCiprl = 0xFFE4;         // = CIPR
constexpr uint32_t kCierl = 0xFFE8;         // = CIER
constexpr uint32_t kCcerl = 0xFFEC;         // = CCER
constexpr uint32_t kErl = 0xFFF0;           // = ER
constexpr uint32_t kEerl = 0xFFF4;          // = EER
constexpr uint32_t kEcrl = 0xFFF8;          // = ECR
constexpr uint32_t kEsrl = 0xFFFC;          // = ESR
constexpr uint32_t kWindowBytes = 0x10000;  // 0x01A00000..0x01A0FFFF: PaRAM + registers
// QDMA, offsets from kQdmaBase (0x02000000).
constexpr uint32_t kQopt = 0x00, kQsrc = 0x04, kQcnt = 0x08, kQdst = 0x0C, kQidx = 0x10;
constexpr uint32_t kQsopt = 0x20, kQssrc = 0x24, kQscnt = 0x28, kQsdst = 0x2C, kQsidx = 0x30;
constexpr uint32_t kQdmaWindowBytes = 0x40;
}  // namespace edma_reg

struct EdmaChannelStats {
    uint64_t events = 0;          // sync events received (VP/timer/ESR/chain)
    uint64_t missed_events = 0;   // events that found their ER bit still set (lost)
    uint64_t chained_events = 0;  // of `events`, those raised by a chained completion
    uint64_t null_events = 0;     // events on an entry with ELECNT = 0 or reserved ESIZE
    uint64_t link_errors = 0;     // LINK pointing outside the PaRAM or not at an entry
    uint64_t requests = 0;        // TRs finished
    uint64_t bursts = 0;
    uint64_t bytes = 0;        // bytes written to the destination
    uint64_t completions = 0;  // final TRs (whole transfers) finished
    uint64_t bus_errors = 0;   // TRs aborted by an error response
    // Per TR: event (ER set / QDMA submit) to first read issued, and to last write done.
    sc_core::sc_time total_start_latency = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_start_latency = sc_core::SC_ZERO_TIME;
    sc_core::sc_time total_end_latency = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_end_latency = sc_core::SC_ZERO_TIME;
};

struct EdmaQueueStats {
    uint64_t requests = 0;  // TRs finished
    uint64_t bursts = 0;
    uint64_t bytes = 0;
    uint64_t max_length = 0;  // most TRs queued at once (including the active one)
    uint64_t blocked = 0;     // submissions deferred because the queue was full (PQAR)
    sc_core::sc_time busy = sc_core::SC_ZERO_TIME;      // time spent in this queue's bursts
    sc_core::sc_time max_wait = sc_core::SC_ZERO_TIME;  // submit -> first read
};

// One finished TR, for timelines (report writers register a callback).
struct EdmaTrRecord {
    unsigned channel = 0;  // 0..63, Edma::kQdmaChannel for QDMA
    unsigned queue = 0;
    sc_core::sc_time event_time;
    sc_core::sc_time start_time;  // first read issued
    sc_core::sc_time end_time;    // last write done
    uint64_t bytes = 0;
    bool final = false;  // the last TR of the transfer (TCINT point)
    bool error = false;
};

// The QDMA register window at 0x02000000: QOPT/QSRC/QCNT/QDST/QIDX hold a request; a write
// to any pseudo-register QSOPT..QSIDX (0x20..0x30) stores the same value and submits it.
class EdmaQdma : public Peripheral {
public:
    EdmaQdma(sc_core::sc_module_name name, const ClockDomain& clock,
             std::function<void()> on_submit);
    EdmaParam request() const;  // current QOPT..QIDX as an entry (RLD = 0)

private:
    Register qopt_, qsrc_, qcnt_, qdst_, qidx_;
    Register qsopt_, qssrc_, qscnt_, qsdst_, qsidx_;
    std::function<void()> on_submit_;
};

class Edma : public Peripheral, public EventReceiver {
public:
    static constexpr unsigned kQdmaChannel = kEdmaChannels;  // stats slot of the QDMA

    // To the system bus (L2, EMIF, VP FIFO windows).
    tlm_utils::simple_initiator_socket<Edma> out;
    // EDMA_INT to the interrupt selector: one pulse per completion code posted to CIPR whose
    // CIER bit is set, and one when a CIER write enables an already pending code.
    EventLine irq;
    // Bind qdma.in at kQdmaBase (window edma_reg::kQdmaWindowBytes); `in` at kEdmaParamBase
    // (window edma_reg::kWindowBytes).
    EdmaQdma qdma;

    SC_HAS_PROCESS(Edma);
    // `clock` is the EDMA clock (EdmaConfig::clock_hz); it must outlive the model.
    Edma(sc_core::sc_module_name name, const ClockDomain& clock, const EdmaConfig& config = {});

    // Synchronisation event `event_id` (= channel number 0..63). Ids >= 64 are counted in
    // unknown_events() and ignored.
    void on_event(unsigned event_id) override;
    // At run.fidelity=field a batch is one latch and a backlog, submitted as one TR where the
    // entry allows (submit_channel); otherwise the events one by one.
    void on_events(unsigned event_id, uint64_t count) override;

    // Direct PaRAM access for the board, firmware helpers and tests (no timing). Throws
    // std::out_of_range when entry >= kEdmaEntries.
    EdmaParam param(unsigned entry) const;
    void set_param(unsigned entry, const EdmaParam& p);

    // The 64-bit channel registers (low half = the *L register, high half = *H).
    uint64_t er() const { return er_; }
    uint64_t eer() const { return eer_; }
    uint64_t cipr() const { return cipr_; }
    uint64_t cier() const { return cier_; }
    uint64_t ccer() const { return ccer_; }
    // Model-side equivalents of register writes (same behaviour as the bus path).
    void write_eer(uint64_t value);
    void write_cier(uint64_t value);
    void write_ccer(uint64_t value);
    void write_esr(uint64_t set_bits);
    void write_ecr(uint64_t clear_bits);
    void clear_cipr(uint64_t clear_bits);

    // Fault injection: a disabled EDMA latches events but submits nothing.
    void set_enabled(bool enabled);
    bool enabled() const { return enabled_; }

    const EdmaConfig& config() const { return config_; }

    // Run-ahead (EdmaConfig::run_ahead) only into windows whose targets take an access at its
    // annotated time and raise no event from it (memories, the EMIF, the video ports' FIFO
    // windows, which wake themselves); the board names them. A burst touching anything else
    // is issued at the simulation time it stands for.
    void allow_run_ahead(uint64_t base, uint64_t bytes) {
        run_ahead_windows_.push_back({base, bytes});
    }
    // SystemC does not show the end of an sc_start as pending activity: the caller says where
    // it is, so a run that stops there has moved exactly the bytes of one that waited.
    void limit_run_ahead(const sc_core::sc_time& until) { run_ahead_until_ = until; }

    // index 0..63, or kQdmaChannel
    const EdmaChannelStats& channel_stats(unsigned channel) const;
    const EdmaQueueStats& queue_stats(unsigned queue) const;
    // TRs queued on `queue`, including the one the TC is serving.
    size_t queue_length(unsigned queue) const;
    // Channels latched in this instant and not yet submitted (prioritize() runs a delta
    // after the events of an instant).
    uint64_t events_awaiting_priority() const { return to_prioritize_; }
    // TR slots of a queue from PQAR (at least 1).
    unsigned queue_capacity(unsigned queue) const;
    uint64_t unknown_events() const { return unknown_events_; }
    uint64_t interrupts() const { return irq.pulses(); }
    // For report.json: {"channels": {"<n>"|"qdma": {...}} for channels that saw any event,
    // "queues": [{"name": "urgent", ...} x4], "unknown_events", "interrupts"}; times in us.
    nlohmann::json stats_json() const;

    // Observers of finished TRs (timeline writer, checkers); each is called in order.
    void add_tr_observer(std::function<void(const EdmaTrRecord&)> observer) {
        observers_.push_back(std::move(observer));
    }
    // Replaces every observer with this one.
    void set_tr_observer(std::function<void(const EdmaTrRecord&)> observer) {
        observers_.clear();
        add_tr_observer(std::move(observer));
    }

protected:
    bool window_access(tlm::tlm_generic_payload& tx, uint64_t offset, bool debug) override;

private:
    // One address stream of a TR: element j of line l is at start + l*line_step + j*elem_step.
    struct Side {
        uint32_t start = 0;
        int64_t elem_step = 0;
        int64_t line_step = 0;
    };
    struct Request {
        unsigned channel = 0;
        unsigned queue = 0;
        bool qdma = false;
        bool final = false;
        EdmaOptions opt;
        uint32_t esize = 4;
        uint32_t elements = 0;  // per line
        uint32_t lines = 0;
        Side src, dst;
        sc_core::sc_time event_time, submit_time, start_time;
        bool started = false;    // TC set-up done
        bool run_ahead = false;  // its bursts may be run ahead (may_run_ahead, at set-up)
        uint64_t bursts = 0;
        uint32_t line = 0, element = 0;  // progress cursor
        uint64_t bytes = 0;
        bool error = false;
    };
    // A 64-bit register as its two CSL halves.
    struct RegPair {
        Register lo, hi;
    };

    // The next burst of a TR: k elements, `bytes` long, from `src` to `dst` (lowest addresses).
    struct Burst {
        uint32_t k = 0;
        uint32_t bytes = 0;
        uint32_t src = 0;
        uint32_t dst = 0;
    };
    struct Window {
        uint64_t base = 0;
        uint64_t bytes = 0;
    };

    void tc_thread();
    Burst plan_burst(const Request& r) const;
    // Every address of both sides lies in windows of allow_run_ahead().
    bool may_run_ahead(const Request& r) const;
    void run_burst(Request& r, const Burst& b, sc_core::sc_time& delay);
    void finish(Request& r, unsigned queue);
    void post_completion(unsigned code);

    void latch_event(unsigned channel, bool forced, bool chained);
    // A delta after the events of an instant: submits them lowest channel first, as the
    // channel controller prioritizes simultaneous events (docs/models/edma.md).
    void prioritize();
    void try_submit(unsigned channel);
    void retry_pending();
    // Turns `arrays` sync events of the channel (more than one only from the field level's
    // backlog) into a TR and updates its entry; returns how many it consumed (>= 1).
    uint32_t submit_channel(unsigned channel, uint32_t arrays = 1);
    void submit_qdma();
    void push_request(Request r);
    // run.fidelity=field: joins r to `back` when it continues it (EdmaConfig::merge_requests).
    static bool merge_into(Request& back, const Request& r);
    // The first condition of merge_into: `back` is a channel TR not yet started that more of
    // the same channel may still join.
    static bool open_to_join(const Request& back, unsigned channel) {
        return !back.started && !back.final && back.channel == channel;
    }
    unsigned queue_of(uint32_t opt_word) const;

    void mirror();
    uint32_t param_word(uint32_t index) const { return param_[index]; }

    EdmaConfig config_;
    bool enabled_;
    std::array<uint32_t, kEdmaParamBytes / 4> param_{};

    uint64_t er_ = 0, eer_ = 0, cipr_ = 0, cier_ = 0, ccer_ = 0, epr_ = 0;
    uint64_t forced_ = 0;  // ER bits set by ESR or a chain: submitted regardless of EER
    std::array<sc_core::sc_time, kEdmaChannels> event_time_{};
    // run.fidelity=field: events that found their ER bit set, submitted with the next TR.
    std::array<uint32_t, kEdmaChannels> backlog_{};

    RegPair cipr_regs_, cier_regs_, ccer_regs_, er_regs_, eer_regs_, ecr_regs_, esr_regs_,
        epr_regs_;
    std::vector<Register> pqar_;  // reserved up front: registered by address
    Register pqsr_;

    std::array<std::deque<Request>, kEdmaQueues> queues_;
    sc_core::sc_event work_event_;
    sc_core::sc_event prioritize_event_;
    uint64_t to_prioritize_ = 0;  // channels latched since prioritize() last ran
    std::vector<Window> run_ahead_windows_;
    sc_core::sc_time run_ahead_until_ = sc_core::sc_max_time();
    std::vector<uint8_t> read_buf_, write_buf_;
    tlm::tlm_generic_payload read_tx_, write_tx_;
    MasterIdExtension* read_ext_;
    MasterIdExtension* write_ext_;

    std::array<EdmaChannelStats, kEdmaChannels + 1> channel_stats_{};
    std::array<EdmaQueueStats, kEdmaQueues> queue_stats_{};
    uint64_t unknown_events_ = 0;
    std::vector<std::function<void(const EdmaTrRecord&)>> observers_;
};

}  // namespace dm642
