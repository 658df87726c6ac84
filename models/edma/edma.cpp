#include "models/edma/edma.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "models/core/params.h"

namespace dm642 {

using sc_core::sc_time;
using sc_core::sc_time_stamp;

EdmaConfig EdmaConfig::from_config(const Config& config) {
    EdmaConfig c;
    const double cpu_mhz = config.get_double("cpu.clock_mhz");
    const int64_t divider = config.get_int("edma.clock_divider");
    c.clock_hz = mhz_to_hz(cpu_mhz / static_cast<double>(divider));
    c.burst_bytes = static_cast<uint32_t>(config.get_int("edma.burst_bytes"));
    c.tr_latency_cycles = static_cast<uint32_t>(config.get_int("edma.tr_latency_cycles"));
    c.burst_overhead_cycles = static_cast<uint32_t>(config.get_int("edma.burst_overhead_cycles"));
    c.enabled = config.get_bool("edma.enabled");
    c.merge_requests = config.get_string("run.fidelity") == "field";
    return c;
}

// ---------------------------------------------------------------------------------------
// QDMA window

EdmaQdma::EdmaQdma(sc_core::sc_module_name name, const ClockDomain& clock,
                   std::function<void()> on_submit)
    : Peripheral(name, edma_reg::kQdmaWindowBytes, clock),
      qopt_("QOPT", edma_reg::kQopt, 0),
      qsrc_("QSRC", edma_reg::kQsrc, 0),
      qcnt_("QCNT", edma_reg::kQcnt, 0),
      qdst_("QDST", edma_reg::kQdst, 0),
      qidx_("QIDX", edma_reg::kQidx, 0),
      qsopt_("QSOPT", edma_reg::kQsopt, 0),
      qssrc_("QSSRC", edma_reg::kQssrc, 0),
      qscnt_("QSCNT", edma_reg::kQscnt, 0),
      qsdst_("QSDST", edma_reg::kQsdst, 0),
      qsidx_("QSIDX", edma_reg::kQsidx, 0),
      on_submit_(std::move(on_submit)) {
    Register* real[] = {&qopt_, &qsrc_, &qcnt_, &qdst_, &qidx_};
    Register* pseudo[] = {&qsopt_, &qssrc_, &qscnt_, &qsdst_, &qsidx_};
    for (int i = 0; i < 5; ++i) {
        add_register(*real[i]);
        add_register(*pseudo[i]);
        Register* target = real[i];
        // The pseudo-register is an alias of the real one whose write also submits the
        // request (csl_edmahal.h: QSOPT..QSIDX at 0x02000020+).
        pseudo[i]->on_write([this, target](uint32_t value, uint32_t) {
            target->set(value);
            if (on_submit_)
                on_submit_();
            return value;
        });
        real[i]->on_write([pseudo = pseudo[i]](uint32_t value, uint32_t) {
            pseudo->set(value);
            return value;
        });
    }
}

EdmaParam EdmaQdma::request() const {
    EdmaParam p;
    p.opt = qopt_.value();
    p.src = qsrc_.value();
    p.cnt = qcnt_.value();
    p.dst = qdst_.value();
    p.idx = qidx_.value();
    return p;
}

// ---------------------------------------------------------------------------------------
// Construction and registers

namespace {

bool streams_contiguously(int64_t step, uint32_t esize) {
    return step == 0 || step == static_cast<int64_t>(esize) || step == -static_cast<int64_t>(esize);
}

}  // namespace

Edma::Edma(sc_core::sc_module_name name, const ClockDomain& clock, const EdmaConfig& config)
    : Peripheral(name, edma_reg::kWindowBytes, clock),
      out("out"),
      qdma("qdma", clock, [this] { submit_qdma(); }),
      config_(config),
      enabled_(config.enabled),
      cipr_regs_{Register("CIPRL", edma_reg::kCiprl, 0), Register("CIPRH", edma_reg::kCiprh, 0)},
      cier_regs_{Register("CIERL", edma_reg::kCierl, 0), Register("CIERH", edma_reg::kCierh, 0)},
      ccer_regs_{Register("CCERL", edma_reg::kCcerl, 0), Register("CCERH", edma_reg::kCcerh, 0)},
      er_regs_{Register("ERL", edma_reg::kErl, 0, Access::kReadOnly),
               Register("ERH", edma_reg::kErh, 0, Access::kReadOnly)},
      eer_regs_{Register("EERL", edma_reg::kEerl, 0), Register("EERH", edma_reg::kEerh, 0)},
      ecr_regs_{Register("ECRL", edma_reg::kEcrl, 0), Register("ECRH", edma_reg::kEcrh, 0)},
      esr_regs_{Register("ESRL", edma_reg::kEsrl, 0), Register("ESRH", edma_reg::kEsrh, 0)},
      epr_regs_{Register("EPRL", edma_reg::kEprl, 0), Register("EPRH", edma_reg::kEprh, 0)},
      pqsr_("PQSR", edma_reg::kPqsr, 0xF, Access::kReadOnly) {
    if (config_.burst_bytes == 0)
        throw std::invalid_argument("edma: burst_bytes must be > 0");
    // PQAR reset values 2, 6, 2, 6 (csl_edmahal.h EDMA_PQARn_PQA_DEFAULT).
    static constexpr uint32_t kPqarReset[kEdmaQueues] = {2, 6, 2, 6};
    pqar_.reserve(kEdmaQueues);
    for (unsigned q = 0; q < kEdmaQueues; ++q) {
        pqar_.emplace_back("PQAR" + std::to_string(q), edma_reg::kPqar0 + 4 * q, kPqarReset[q],
                           Access::kReadWrite, 0x7u);
        add_register(pqar_.back());
    }
    for (auto& reg : pqar_) {
        // More room in a queue may unblock pending channels.
        reg.on_write([this, &reg](uint32_t v, uint32_t) {
            reg.set(v);
            retry_pending();
            mirror();
            return v;
        });
    }
    add_register(pqsr_);

    for (RegPair* pair : {&er_regs_, &eer_regs_, &cier_regs_, &ccer_regs_, &epr_regs_, &cipr_regs_,
                          &ecr_regs_, &esr_regs_}) {
        add_register(pair->lo);
        add_register(pair->hi);
    }

    // Write behaviour of each half; `shift` selects the half of the 64-bit state.
    auto hook = [this](RegPair& pair, auto&& apply) {
        for (int half = 0; half < 2; ++half) {
            Register& r = half == 0 ? pair.lo : pair.hi;
            const unsigned shift = half == 0 ? 0 : 32;
            r.on_write([this, &r, shift, apply](uint32_t v, uint32_t) {
                apply(static_cast<uint64_t>(v) << shift, 0xFFFFFFFFull << shift);
                mirror();
                return r.value();  // the state as mirror() wrote it back
            });
        }
    };
    hook(eer_regs_, [this](uint64_t v, uint64_t m) { write_eer((eer_ & ~m) | v); });
    hook(cier_regs_, [this](uint64_t v, uint64_t m) { write_cier((cier_ & ~m) | v); });
    hook(ccer_regs_, [this](uint64_t v, uint64_t m) { write_ccer((ccer_ & ~m) | v); });
    hook(epr_regs_, [this](uint64_t v, uint64_t m) { epr_ = (epr_ & ~m) | v; });
    hook(cipr_regs_, [this](uint64_t v, uint64_t) { clear_cipr(v); });  // write 1 to clear
    hook(ecr_regs_, [this](uint64_t v, uint64_t) { write_ecr(v); });
    hook(esr_regs_, [this](uint64_t v, uint64_t) { write_esr(v); });

    read_buf_.resize(config_.burst_bytes);
    write_buf_.resize(config_.burst_bytes);
    read_ext_ = new MasterIdExtension;
    write_ext_ = new MasterIdExtension;
    read_tx_.set_extension(read_ext_);  // the payloads own (and free) their extensions
    write_tx_.set_extension(write_ext_);

    SC_THREAD(tc_thread);
    SC_METHOD(prioritize);
    sensitive << prioritize_event_;
    dont_initialize();
    mirror();
}

// Registers are the bus view of the 64-bit state; the model keeps the state in integers and
// copies it out after every change so debug reads (which bypass hooks) see the truth.
void Edma::mirror() {
    auto put = [](RegPair& p, uint64_t v) {
        p.lo.set(static_cast<uint32_t>(v));
        p.hi.set(static_cast<uint32_t>(v >> 32));
    };
    put(er_regs_, er_);
    put(eer_regs_, eer_);
    put(cipr_regs_, cipr_);
    put(cier_regs_, cier_);
    put(ccer_regs_, ccer_);
    put(epr_regs_, epr_);
    put(ecr_regs_, 0);  // ECR and ESR read back as 0: they act on ER
    put(esr_regs_, 0);
    uint32_t pqsr = 0;
    for (unsigned q = 0; q < kEdmaQueues; ++q) {
        if (queues_[q].empty())
            pqsr |= 1u << q;
    }
    pqsr_.set(pqsr);
}

// ---------------------------------------------------------------------------------------
// PaRAM

bool Edma::window_access(tlm::tlm_generic_payload& tx, uint64_t offset, bool) {
    if (offset >= kEdmaParamBytes)
        return false;
    const unsigned length = tx.get_data_length();
    if (tx.get_command() != tlm::TLM_READ_COMMAND && tx.get_command() != tlm::TLM_WRITE_COMMAND) {
        tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return true;
    }
    if (tx.get_byte_enable_ptr() != nullptr) {
        tx.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return true;
    }
    // PaRAM is word-organised: whole aligned words only (several words at once for loaders).
    if ((offset & 3u) != 0) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return true;
    }
    if (length == 0 || (length & 3u) != 0 || tx.get_streaming_width() != length) {
        tx.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return true;
    }
    if (offset + length > kEdmaParamBytes) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return true;
    }
    auto* words = reinterpret_cast<uint8_t*>(param_.data()) + offset;
    if (tx.is_read()) {
        std::memcpy(tx.get_data_ptr(), words, length);
    } else {
        std::memcpy(words, tx.get_data_ptr(), length);
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return true;
}

EdmaParam Edma::param(unsigned entry) const {
    if (entry >= kEdmaEntries)
        throw std::out_of_range("edma: PaRAM entry out of range");
    const uint32_t w = entry * kEdmaEntryBytes / 4;
    EdmaParam p;
    p.opt = param_[w];
    p.src = param_[w + 1];
    p.cnt = param_[w + 2];
    p.dst = param_[w + 3];
    p.idx = param_[w + 4];
    p.rld = param_[w + 5];
    return p;
}

void Edma::set_param(unsigned entry, const EdmaParam& p) {
    if (entry >= kEdmaEntries)
        throw std::out_of_range("edma: PaRAM entry out of range");
    const uint32_t w = entry * kEdmaEntryBytes / 4;
    param_[w] = p.opt;
    param_[w + 1] = p.src;
    param_[w + 2] = p.cnt;
    param_[w + 3] = p.dst;
    param_[w + 4] = p.idx;
    param_[w + 5] = p.rld;
}

// ---------------------------------------------------------------------------------------
// Channel controller

void Edma::write_eer(uint64_t value) {
    eer_ = value;
    retry_pending();  // events latched while disabled are serviced once enabled
    mirror();
}

void Edma::write_cier(uint64_t value) {
    const uint64_t newly = value & ~cier_;
    cier_ = value;
    if ((newly & cipr_) != 0)
        irq.pulse();
    mirror();
}

void Edma::write_ccer(uint64_t value) {
    ccer_ = value;
    mirror();
}

void Edma::write_esr(uint64_t set_bits) {
    for (unsigned ch = 0; ch < kEdmaChannels; ++ch) {
        if ((set_bits >> ch) & 1u)
            latch_event(ch, true, false);
    }
    mirror();
}

void Edma::write_ecr(uint64_t clear_bits) {
    er_ &= ~clear_bits;
    forced_ &= ~clear_bits;
    for (unsigned ch = 0; ch < kEdmaChannels; ++ch) {
        if ((clear_bits >> ch) & 1u)
            backlog_[ch] = 0;
    }
    mirror();
}

void Edma::clear_cipr(uint64_t clear_bits) {
    cipr_ &= ~clear_bits;
    mirror();
}

void Edma::set_enabled(bool enabled) {
    enabled_ = enabled;
    if (enabled_) {
        retry_pending();
        work_event_.notify(sc_core::SC_ZERO_TIME);
    }
    mirror();
}

void Edma::on_event(unsigned event_id) {
    if (event_id >= kEdmaChannels) {
        ++unknown_events_;
        return;
    }
    latch_event(event_id, false, false);
    mirror();
}

void Edma::on_events(unsigned event_id, uint64_t count) {
    if (!config_.merge_requests || event_id >= kEdmaChannels || count <= 1) {
        EventReceiver::on_events(event_id, count);
        return;
    }
    // The first latches ER as on_event does; the rest are the backlog of an ER bit already
    // set (latch_event at field level), submitted with it.
    channel_stats_[event_id].events += count - 1;
    backlog_[event_id] += static_cast<uint32_t>(count - 1);
    on_event(event_id);
}

void Edma::latch_event(unsigned channel, bool forced, bool chained) {
    EdmaChannelStats& s = channel_stats_[channel];
    ++s.events;
    if (chained)
        ++s.chained_events;
    const uint64_t bit = 1ull << channel;
    if ((er_ & bit) && config_.merge_requests) {
        // A field's events arrive together here, an artefact of the field-level video port
        // (on the hardware they are a line apart): kept, and joined to the channel's TR.
        ++backlog_[channel];
    } else if (er_ & bit) {
        // ER is one bit per channel: an event on a still-pending channel is lost.
        ++s.missed_events;
    } else {
        er_ |= bit;
        event_time_[channel] = sc_time_stamp();
    }
    if (forced)
        forced_ |= bit;
    // Events of one instant are submitted together, lowest channel first (prioritize()), so
    // the queue order of simultaneous events does not depend on the order in which SystemC
    // runs their sources.
    to_prioritize_ |= bit;
    prioritize_event_.notify(sc_core::SC_ZERO_TIME);
}

void Edma::prioritize() {
    const uint64_t latched = to_prioritize_;
    to_prioritize_ = 0;
    for (uint64_t pending = latched; pending != 0; pending &= pending - 1)
        try_submit(static_cast<unsigned>(__builtin_ctzll(pending)));
    mirror();
}

unsigned Edma::queue_of(uint32_t opt_word) const {
    // PRI 4..7 are reserved on C64x; they are served as low priority.
    return std::min<unsigned>(opt_priority(opt_word), kEdmaQueues - 1);
}

unsigned Edma::queue_capacity(unsigned queue) const {
    return std::max<uint32_t>(1u, pqar_.at(queue).value() & 0x7u);
}

void Edma::try_submit(unsigned channel) {
    const uint64_t bit = 1ull << channel;
    if (!(er_ & bit) || !enabled_)
        return;
    if (!(eer_ & bit) && !(forced_ & bit))
        return;
    const unsigned q = queue_of(param_word(channel * kEdmaEntryBytes / 4));
    // A full queue still takes a TR that will join its tail instead of taking a slot.
    const bool joins_back =
        config_.merge_requests && !queues_[q].empty() && open_to_join(queues_[q].back(), channel);
    if (queues_[q].size() >= queue_capacity(q) && !joins_back) {
        ++queue_stats_[q].blocked;  // retried when a TR of this queue finishes
        return;
    }
    er_ &= ~bit;
    forced_ &= ~bit;
    submit_channel(channel);
    // Events kept while ER was set (run.fidelity=field) follow at once: they join the TR
    // just queued, so the whole backlog needs no further queue slot.
    while (backlog_[channel] > 0)
        backlog_[channel] -= submit_channel(channel, backlog_[channel]);
}

void Edma::retry_pending() {
    // Lowest channel first, as a scan of ER would; a submission clears only its own bit and
    // sets none, so walking the bits set at the start is the same scan without the 64 tests
    // (this runs after every TR).
    // Events latched in this instant wait for prioritize(), which sorts them.
    for (uint64_t pending = er_ & ~to_prioritize_; pending != 0; pending &= pending - 1)
        try_submit(static_cast<unsigned>(__builtin_ctzll(pending)));
}

namespace {

// Address streams of one side (source or destination) for a TR of `elements` per line.
// 2D side: elements of a line (array) are contiguous, FRMIDX is the start-to-start offset of
// consecutive arrays (the CSL VP example programs FRMIDX = line bytes for packed lines).
// 1D side: fixed/increment/decrement by the element size; index mode steps ELEIDX between
// elements and FRMIDX from the last element of a frame to the first of the next.
struct Steps {
    int64_t elem = 0;
    int64_t frame_end = 0;  // 1D: last element of a frame -> first of the next
    int64_t line = 0;       // start-to-start of consecutive lines of `elements`
};

Steps side_steps(bool is_2d, EdmaAddressMode mode, uint32_t esize, int32_t eleidx, int32_t frmidx,
                 uint32_t elements) {
    const int64_t es = esize;
    Steps s;
    if (is_2d) {
        s.elem = mode == EdmaAddressMode::kFixed       ? 0
                 : mode == EdmaAddressMode::kDecrement ? -es
                                                       : es;
        s.line = mode == EdmaAddressMode::kFixed ? 0 : frmidx;
        s.frame_end = s.line;
        return s;
    }
    switch (mode) {
        case EdmaAddressMode::kFixed:
            break;
        case EdmaAddressMode::kIncrement:
            s.elem = es;
            s.frame_end = es;
            break;
        case EdmaAddressMode::kDecrement:
            s.elem = -es;
            s.frame_end = -es;
            break;
        case EdmaAddressMode::kIndex:
            s.elem = eleidx;
            s.frame_end = frmidx;
            break;
    }
    s.line = static_cast<int64_t>(elements > 0 ? elements - 1 : 0) * s.elem + s.frame_end;
    return s;
}

uint32_t advance(uint32_t addr, int64_t delta) {
    return static_cast<uint32_t>(static_cast<int64_t>(addr) + delta);
}

}  // namespace

uint32_t Edma::submit_channel(unsigned channel, uint32_t arrays) {
    EdmaParam p = param(channel);
    const EdmaOptions opt = p.options();
    const uint32_t es = edma_element_bytes(opt.esize);
    EdmaChannelStats& s = channel_stats_[channel];
    if (p.elecnt() == 0 || es == 0) {
        ++s.null_events;  // the null entry (or a reserved ESIZE): nothing to move
        return 1;
    }
    const bool two_d = opt.src_2d || opt.dst_2d;
    uint32_t taken = 1;
    Request r;
    r.channel = channel;
    r.queue = queue_of(p.opt);
    r.opt = opt;
    r.esize = es;
    r.event_time = event_time_[channel];
    bool element_sync_1d = false;
    if (!two_d && !opt.frame_sync) {
        element_sync_1d = true;  // one element per event
        r.elements = 1;
        r.lines = 1;
        r.final = p.elecnt() == 1 && p.frmcnt() == 0;
    } else if (!opt.frame_sync || !two_d) {
        r.elements = p.elecnt();  // 1D frame sync: a frame; 2D array sync: an array
        r.lines = 1;
        r.final = p.frmcnt() == 0;
    } else {
        r.elements = p.elecnt();  // 2D block sync: the whole block
        r.lines = p.frmcnt() + 1;
        r.final = true;
    }
    const Steps ss = side_steps(opt.src_2d, opt.sum, es, p.eleidx(), p.frmidx(), p.elecnt());
    const Steps ds = side_steps(opt.dst_2d, opt.dum, es, p.eleidx(), p.frmidx(), p.elecnt());
    r.src = {p.src, ss.elem, ss.line};
    r.dst = {p.dst, ds.elem, ds.line};
    // Several array-synchronised events of one 2D entry at once (the field level's backlog):
    // the arrays before the final one form a single run when both sides continue from one
    // array to the next (a fixed FIFO source, packed destination lines), which is the TR the
    // joined ones would make.
    const int64_t array_bytes = static_cast<int64_t>(p.elecnt()) * es;
    if (arrays > 1 && two_d && !opt.frame_sync && !r.final && ss.elem == 0 && ss.line == 0 &&
        ds.elem == es && ds.line == array_bytes) {
        taken = std::min<uint32_t>(arrays, p.frmcnt());  // every one of them non-final
        r.elements = p.elecnt() * taken;
    }

    // The controller updates the entry for the next event as the TR leaves (hardware does so
    // at submission, so the TR carries a snapshot of the parameters).
    if (r.final) {
        if (opt.link) {
            const auto target = edma_entry_of_link(p.link());
            if (target) {
                p = param(*target);
            } else {
                ++s.link_errors;
                p.cnt = 0;
            }
        } else {
            p.cnt = 0;  // exhausted: a further event is a null transfer
        }
    } else if (element_sync_1d) {
        if (p.elecnt() > 1) {
            p.set_counts(p.frmcnt(), p.elecnt() - 1);
            p.src = advance(p.src, ss.elem);
            p.dst = advance(p.dst, ds.elem);
        } else {
            p.set_counts(p.frmcnt() - 1, p.elerld());
            p.src = advance(p.src, ss.frame_end);
            p.dst = advance(p.dst, ds.frame_end);
        }
    } else {
        p.set_counts(p.frmcnt() - taken, p.elecnt());
        p.src = advance(p.src, ss.line * taken);
        p.dst = advance(p.dst, ds.line * taken);
    }
    set_param(channel, p);
    push_request(std::move(r));
    return taken;
}

void Edma::submit_qdma() {
    const EdmaParam p = qdma.request();
    const EdmaOptions opt = p.options();
    const uint32_t es = edma_element_bytes(opt.esize);
    EdmaChannelStats& s = channel_stats_[kQdmaChannel];
    ++s.events;
    if (p.elecnt() == 0 || es == 0) {
        ++s.null_events;
        return;
    }
    // A QDMA request is one TR for the whole transfer (frame-synchronised, no linking).
    Request r;
    r.channel = kQdmaChannel;
    r.qdma = true;
    r.queue = queue_of(p.opt);
    r.opt = opt;
    r.esize = es;
    r.elements = p.elecnt();
    r.lines = p.frmcnt() + 1;
    r.final = true;
    r.event_time = sc_time_stamp();
    const Steps ss = side_steps(opt.src_2d, opt.sum, es, p.eleidx(), p.frmidx(), p.elecnt());
    const Steps ds = side_steps(opt.dst_2d, opt.dum, es, p.eleidx(), p.frmidx(), p.elecnt());
    r.src = {p.src, ss.elem, ss.line};
    r.dst = {p.dst, ds.elem, ds.line};
    push_request(std::move(r));
    mirror();
}

bool Edma::merge_into(Request& back, const Request& r) {
    const bool mergeable =
        open_to_join(back, r.channel) && !back.qdma && !r.qdma && back.lines == 1 && r.lines == 1 &&
        back.esize == r.esize && back.src.start == r.src.start && back.src.elem_step == 0 &&
        r.src.elem_step == 0 && back.dst.elem_step == back.esize && r.dst.elem_step == r.esize &&
        r.dst.start == back.dst.start + back.elements * back.esize;
    if (!mergeable)
        return false;
    back.elements += r.elements;
    back.final = r.final;
    back.opt = r.opt;  // the completion code the joined TR posts
    return true;
}

void Edma::push_request(Request r) {
    r.submit_time = sc_time_stamp();
    const unsigned q = r.queue;
    if (config_.merge_requests && !queues_[q].empty() && merge_into(queues_[q].back(), r))
        return;
    queues_[q].push_back(std::move(r));
    queue_stats_[q].max_length = std::max<uint64_t>(queue_stats_[q].max_length, queues_[q].size());
    work_event_.notify(sc_core::SC_ZERO_TIME);
}

// ---------------------------------------------------------------------------------------
// Transfer controller

void Edma::tc_thread() {
    // The TC's own clock is `kernel + ahead`: `kernel` is sc_time_stamp() (read again only
    // after a wait), `ahead` the time run ahead of it and not yet waited for
    // (EdmaConfig::run_ahead). Nothing else runs while ahead is non-zero.
    sc_time kernel = sc_time_stamp();
    sc_time ahead = sc_core::SC_ZERO_TIME;
    auto wait_until = [&](const sc_time& until) {
        wait(until - kernel);
        kernel = sc_time_stamp();
        ahead = sc_core::SC_ZERO_TIME;
    };
    // Lets the TC's clock reach `until`: kept when that is strictly before anything else is
    // due (so no other process can see the difference), waited for otherwise.
    auto spend_until = [&](const sc_time& until) {
        if (config_.run_ahead &&
            until < std::min(kernel + sc_core::sc_time_to_pending_activity(), run_ahead_until_)) {
            ahead = until - kernel;
            return;
        }
        wait_until(until);
    };
    for (;;) {
        Request* r = nullptr;
        unsigned q = 0;
        if (enabled_) {
            for (q = 0; q < kEdmaQueues; ++q) {
                if (!queues_[q].empty()) {
                    r = &queues_[q].front();
                    break;
                }
            }
        }
        if (r == nullptr) {
            if (ahead != sc_core::SC_ZERO_TIME)  // not reached: nothing can empty the queue
                wait_until(kernel + ahead);
            wait(work_event_);
            kernel = sc_time_stamp();
            continue;
        }
        if (!r->started) {
            // TR set-up in the TC; arbitration runs again afterwards, so a more urgent TR
            // that arrived meanwhile goes first.
            const sc_time local = kernel + ahead;
            spend_until(local + clock().delay_for(local, config_.tr_latency_cycles));
            r->started = true;  // from here nothing joins the TR (open_to_join)
            r->run_ahead = may_run_ahead(*r);
            continue;
        }
        if (!r->run_ahead && ahead != sc_core::SC_ZERO_TIME)
            wait_until(kernel + ahead);  // a register window sees the burst at the kernel's time
        const sc_time burst_start = kernel + ahead;
        if (r->bursts == 0) {
            // The first read is issued now (a more urgent TR may have run after the set-up).
            r->start_time = burst_start;
            queue_stats_[q].max_wait =
                std::max(queue_stats_[q].max_wait, r->start_time - r->submit_time);
        }
        ++r->bursts;
        sc_time delay = ahead;
        run_burst(*r, plan_burst(*r), delay);
        sc_time end = kernel + delay;
        end += clock().delay_for(end, config_.burst_overhead_cycles);
        const bool done = r->error || r->line >= r->lines;
        if (done)
            wait_until(end);  // finish() posts the completion, observers read the time: at `end`
        else
            spend_until(end);
        queue_stats_[q].busy += end - burst_start;
        ++queue_stats_[q].bursts;
        ++channel_stats_[r->channel].bursts;
        if (done) {
            finish(*r, q);
            queues_[q].pop_front();
            retry_pending();
            mirror();
        }
    }
}

Edma::Burst Edma::plan_burst(const Request& r) const {
    const uint32_t es = r.esize;
    const uint32_t remaining = r.elements - r.element;
    uint32_t k =
        config_.merge_requests ? remaining : std::max<uint32_t>(1u, config_.burst_bytes / es);
    k = std::min(k, remaining);
    if (!streams_contiguously(r.src.elem_step, es) || !streams_contiguously(r.dst.elem_step, es)) {
        k = 1;  // scattered elements (index mode): one element per transaction
    }
    // Start address of the k-element run on one side.
    auto run_address = [&](const Side& side) {
        const uint32_t first =
            advance(side.start, static_cast<int64_t>(r.line) * side.line_step +
                                    static_cast<int64_t>(r.element) * side.elem_step);
        return side.elem_step < 0 ? advance(first, side.elem_step * (k - 1)) : first;
    };
    Burst b;
    b.k = k;
    b.bytes = k * es;
    b.src = run_address(r.src);
    b.dst = run_address(r.dst);
    return b;
}

bool Edma::may_run_ahead(const Request& r) const {
    // Addresses are linear in the line and element counters, so each side's extremes are at
    // the corners; a fixed-address side (a FIFO window) moves its bytes through one address.
    auto inside = [this, &r](const Side& side) {
        const int64_t last_line = std::max<int64_t>(0, int64_t{r.lines} - 1);
        const int64_t last_element = std::max<int64_t>(0, int64_t{r.elements} - 1);
        int64_t lo = side.start;
        int64_t hi = side.start;
        for (const int64_t l : {int64_t{0}, last_line}) {
            for (const int64_t j : {int64_t{0}, last_element}) {
                const int64_t a = int64_t{side.start} + l * side.line_step + j * side.elem_step;
                lo = std::min(lo, a);
                hi = std::max(hi, a);
            }
        }
        hi += side.elem_step == 0 ? 1 : r.esize;  // exclusive
        if (lo < 0 || hi > (int64_t{1} << 32))
            return false;  // wraps around the address space
        for (const Window& w : run_ahead_windows_) {
            if (static_cast<uint64_t>(lo) >= w.base &&
                static_cast<uint64_t>(hi) <= w.base + w.bytes)
                return true;
        }
        return false;
    };
    return inside(r.src) && inside(r.dst);
}

void Edma::run_burst(Request& r, const Burst& b, sc_time& delay) {
    const uint32_t es = r.esize;
    const uint32_t k = b.k;
    const uint32_t bytes = b.bytes;
    if (read_buf_.size() < bytes) {
        read_buf_.resize(bytes);
        write_buf_.resize(bytes);
    }
    auto prepare = [&](tlm::tlm_generic_payload& tx, MasterIdExtension* ext, const Side& side,
                       uint32_t address, tlm::tlm_command cmd, uint8_t* buf) {
        tx.set_command(cmd);
        tx.set_address(address);
        tx.set_data_ptr(buf);
        tx.set_data_length(bytes);
        // A fixed address (FIFO window) is a TLM streaming burst of element-size beats.
        tx.set_streaming_width(side.elem_step == 0 ? es : bytes);
        tx.set_byte_enable_ptr(nullptr);
        tx.set_byte_enable_length(0);
        tx.set_dmi_allowed(false);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        ext->kind = r.qdma ? MasterKind::kQdma : MasterKind::kEdma;
        ext->priority = static_cast<uint8_t>(r.queue);
        ext->channel = static_cast<uint16_t>(r.channel);
    };

    prepare(read_tx_, read_ext_, r.src, b.src, tlm::TLM_READ_COMMAND, read_buf_.data());
    out->b_transport(read_tx_, delay);
    if (!read_tx_.is_response_ok()) {
        r.error = true;
        return;
    }
    // Element order differs when exactly one side walks downwards; otherwise the read's
    // buffer is written as it is.
    uint8_t* written = read_buf_.data();
    if ((r.src.elem_step < 0) != (r.dst.elem_step < 0) && k > 1) {
        for (uint32_t j = 0; j < k; ++j) {
            std::memcpy(&write_buf_[(k - 1 - j) * es], &read_buf_[j * es], es);
        }
        written = write_buf_.data();
    }
    prepare(write_tx_, write_ext_, r.dst, b.dst, tlm::TLM_WRITE_COMMAND, written);
    out->b_transport(write_tx_, delay);
    if (!write_tx_.is_response_ok()) {
        r.error = true;
        return;
    }
    r.bytes += bytes;
    r.element += k;
    if (r.element >= r.elements) {
        r.element = 0;
        ++r.line;
    }
}

void Edma::finish(Request& r, unsigned queue) {
    const sc_time now = sc_time_stamp();
    EdmaChannelStats& s = channel_stats_[r.channel];
    EdmaQueueStats& qs = queue_stats_[queue];
    ++s.requests;
    ++qs.requests;
    s.bytes += r.bytes;
    qs.bytes += r.bytes;
    const sc_time start_latency = r.start_time - r.event_time;
    const sc_time end_latency = now - r.event_time;
    s.total_start_latency += start_latency;
    s.max_start_latency = std::max(s.max_start_latency, start_latency);
    s.total_end_latency += end_latency;
    s.max_end_latency = std::max(s.max_end_latency, end_latency);
    if (r.error) {
        ++s.bus_errors;  // no completion code: the transfer did not happen
    } else if (r.final) {
        ++s.completions;
        if (r.opt.tcint)
            post_completion(r.opt.tcc);
    } else if (r.opt.atcint) {
        post_completion(r.opt.atcc);
    }
    if (!observers_.empty()) {
        EdmaTrRecord rec;
        rec.channel = r.channel;
        rec.queue = queue;
        rec.event_time = r.event_time;
        rec.start_time = r.start_time;
        rec.end_time = now;
        rec.bytes = r.bytes;
        rec.final = r.final;
        rec.error = r.error;
        for (const auto& observer : observers_)
            observer(rec);
    }
}

void Edma::post_completion(unsigned code) {
    const uint64_t bit = 1ull << (code & 63u);
    cipr_ |= bit;
    if (cier_ & bit)
        irq.pulse();
    // Chaining: the completion code names the channel to trigger (CCER enables it; the
    // chained event does not need EER, as for ESR).
    if (ccer_ & bit)
        latch_event(code & 63u, true, true);
    mirror();
}

const EdmaChannelStats& Edma::channel_stats(unsigned channel) const {
    return channel_stats_.at(channel);
}

const EdmaQueueStats& Edma::queue_stats(unsigned queue) const {
    return queue_stats_.at(queue);
}

nlohmann::json Edma::stats_json() const {
    auto us = [](const sc_time& t) { return t.to_seconds() * 1e6; };
    nlohmann::json channels = nlohmann::json::object();
    for (unsigned ch = 0; ch <= kEdmaChannels; ++ch) {
        const EdmaChannelStats& s = channel_stats_[ch];
        if (s.events == 0 && s.requests == 0)
            continue;
        const double n = s.requests == 0 ? 1.0 : static_cast<double>(s.requests);
        channels[ch == kQdmaChannel ? std::string("qdma") : std::to_string(ch)] = {
            {"events", s.events},
            {"missed_events", s.missed_events},
            {"chained_events", s.chained_events},
            {"null_events", s.null_events},
            {"link_errors", s.link_errors},
            {"requests", s.requests},
            {"bursts", s.bursts},
            {"bytes", s.bytes},
            {"completions", s.completions},
            {"bus_errors", s.bus_errors},
            {"start_latency_us_mean", us(s.total_start_latency) / n},
            {"start_latency_us_max", us(s.max_start_latency)},
            {"end_latency_us_mean", us(s.total_end_latency) / n},
            {"end_latency_us_max", us(s.max_end_latency)},
        };
    }
    nlohmann::json queues = nlohmann::json::array();
    for (unsigned q = 0; q < kEdmaQueues; ++q) {
        const EdmaQueueStats& s = queue_stats_[q];
        queues.push_back({{"name", edma_priority_name(q)},
                          {"requests", s.requests},
                          {"bursts", s.bursts},
                          {"bytes", s.bytes},
                          {"max_length", s.max_length},
                          {"blocked", s.blocked},
                          {"busy_us", us(s.busy)},
                          {"max_wait_us", us(s.max_wait)}});
    }
    return {{"channels", channels},
            {"queues", queues},
            {"unknown_events", unknown_events_},
            {"interrupts", irq.pulses()}};
}

size_t Edma::queue_length(unsigned queue) const {
    return queues_.at(queue).size();
}

}  // namespace dm642
