#include "models/emif/emif.h"

#include <algorithm>
#include <stdexcept>

#include "models/core/params.h"

namespace dm642 {

namespace {

// Field positions from TI CSL csl_emifahal.h (dm642-facts.md S6).
constexpr unsigned kSdbszLsb = 30, kSdrszLsb = 28, kSdcszLsb = 26, kRfenLsb = 25, kInitLsb = 24;
constexpr unsigned kTrcdLsb = 20, kTrpLsb = 16, kTrcLsb = 12;
constexpr unsigned kPeriodLsb = 0, kPeriodWidth = 12, kCntrLsb = 12;
constexpr unsigned kTclLsb = 0;
constexpr uint32_t kCectlMtypeSdram64 = 0xD;  // MTYPE field, bits 7..4
// EVM/SEED-DM642 SDEXT (dm642-facts.md 3, S16): the fields this model does not time keep the
// board's values.
constexpr uint32_t kEvmSdext = 0x001FAF4D;

uint32_t sdcsz_code(uint32_t col_bits) {
    switch (col_bits) {
        case 8:
            return 1;
        case 9:
            return 0;
        default:
            return 2;  // 10
    }
}

uint32_t col_bits_of(uint32_t code) {
    switch (code) {
        case 0:
            return 9;
        case 1:
            return 8;
        default:
            return 10;
    }
}

}  // namespace

EmifConfig EmifConfig::from(const Config& config) {
    EmifConfig c;
    c.clock_mhz = config.get_double("emif.clock_mhz");
    c.geometry = sdram_geometry_from(config);
    c.timing = sdram_timing_from(config);
    c.burst_bytes = static_cast<uint32_t>(config.get_int("emif.burst_bytes"));
    c.arbitration = config.get_string("emif.arbitration") == "fifo" ? EmifArbitration::kFifo
                                                                    : EmifArbitration::kPriority;
    return c;
}

// ---------------------------------------------------------------------------- registers

uint32_t EmifRegisters::encode_sdctl(const SdramGeometry& g, const SdramTiming& t) {
    uint32_t v = 0;
    v = set_field(v, kSdbszLsb, 1, g.banks == 4 ? 1 : 0);
    v = set_field(v, kSdrszLsb, 2, g.row_bits - 11);
    v = set_field(v, kSdcszLsb, 2, sdcsz_code(g.col_bits));
    v = set_field(v, kRfenLsb, 1, t.refresh_enabled ? 1 : 0);
    // Register fields hold "cycles - 1" (assumption stated in platform_params.cpp).
    v = set_field(v, kTrcdLsb, 4, t.trcd - 1);
    v = set_field(v, kTrpLsb, 4, t.trp - 1);
    v = set_field(v, kTrcLsb, 4, t.trc - 1);
    return v;
}

uint32_t EmifRegisters::encode_sdtim(const SdramTiming& t) {
    const uint32_t period =
        static_cast<uint32_t>(std::min<uint64_t>(t.refresh_period_cycles, 0xFFF));
    return set_field(set_field(0, kPeriodLsb, kPeriodWidth, period), kCntrLsb, 12, period);
}

uint32_t EmifRegisters::encode_sdext(const SdramTiming& t) {
    return set_field(kEvmSdext, kTclLsb, 1, t.cas_latency == 3 ? 1 : 0);
}

EmifRegisters::EmifRegisters(sc_core::sc_module_name name, const ClockDomain& eclk, Sdram& sdram,
                             uint32_t latency_cycles)
    : Peripheral(name, kEmifRegisterWindow, eclk, latency_cycles, latency_cycles),
      gblctl("GBLCTL", 0x00, 0),
      cectl1("CECTL1", 0x04, 0),
      cectl0("CECTL0", 0x08, kCectlMtypeSdram64 << 4),
      cectl2("CECTL2", 0x10, 0),
      cectl3("CECTL3", 0x14, 0),
      sdctl("SDCTL", 0x18, encode_sdctl(sdram.geometry(), sdram.timing())),
      sdtim("SDTIM", 0x1C, encode_sdtim(sdram.timing())),
      sdext("SDEXT", 0x20, encode_sdext(sdram.timing())),
      cesec1("CESEC1", 0x44, 0),
      cesec0("CESEC0", 0x48, 0),
      cesec2("CESEC2", 0x50, 0),
      cesec3("CESEC3", 0x54, 0),
      sdram_(sdram) {
    for (Register* r : {&gblctl, &cectl1, &cectl0, &cectl2, &cectl3, &sdctl, &sdtim, &sdext,
                        &cesec1, &cesec0, &cesec2, &cesec3}) {
        add_register(*r);
    }
    sdctl.on_write([this](uint32_t v, uint32_t) { return write_sdctl(v); });
    sdtim.on_write([this](uint32_t v, uint32_t) { return write_sdtim(v); });
    sdext.on_write([this](uint32_t v, uint32_t) { return write_sdext(v); });
    // CNTR counts down to the next refresh; derive it instead of ticking it.
    sdtim.on_read([this](uint32_t stored) {
        const uint64_t now = clock().next_cycle_at_or_after(sc_core::sc_time_stamp());
        const uint64_t next = sdram_.next_refresh_cycle();
        const uint64_t left = next > now ? std::min<uint64_t>(next - now, 0xFFF) : 0;
        return set_field(stored, kCntrLsb, 12, static_cast<uint32_t>(left));
    });
}

uint32_t EmifRegisters::write_sdctl(uint32_t v) {
    SdramTiming t = sdram_.timing();
    t.refresh_enabled = get_field(v, kRfenLsb, 1) != 0;
    t.trcd = get_field(v, kTrcdLsb, 4) + 1;
    t.trp = get_field(v, kTrpLsb, 4) + 1;
    t.trc = get_field(v, kTrcLsb, 4) + 1;
    sdram_.set_timing(t);
    const uint32_t banks = get_field(v, kSdbszLsb, 1) ? 4 : 2;
    const uint32_t rows = std::min<uint32_t>(get_field(v, kSdrszLsb, 2), 2) + 11;
    const uint32_t cols = col_bits_of(get_field(v, kSdcszLsb, 2));
    const SdramGeometry& g = sdram_.geometry();
    // INIT runs the power-up sequence, which precharges every bank.
    if (banks != g.banks || rows != g.row_bits || cols != g.col_bits) {
        sdram_.set_geometry(banks, rows, cols);
    } else if (get_field(v, kInitLsb, 1)) {
        sdram_.close_all_rows();
    }
    return set_field(v, kInitLsb, 1, 0);
}

uint32_t EmifRegisters::write_sdtim(uint32_t v) {
    const uint32_t period = get_field(v, kPeriodLsb, kPeriodWidth);
    if (period != 0) {
        SdramTiming t = sdram_.timing();
        t.refresh_period_cycles = period;
        sdram_.set_timing(t);
    }
    return set_field(v, kCntrLsb, 12, period);
}

uint32_t EmifRegisters::write_sdext(uint32_t v) {
    SdramTiming t = sdram_.timing();
    t.cas_latency = get_field(v, kTclLsb, 1) ? 3 : 2;
    sdram_.set_timing(t);
    return v;
}

// ---------------------------------------------------------------------------- EMIF

Emif::Emif(sc_core::sc_module_name name, const EmifConfig& config)
    : sc_core::sc_module(name),
      data("data"),
      config_(config),
      eclk_(std::string(this->name()) + ".eclk", mhz_to_hz(config.clock_mhz)),
      sdram_(config.geometry, config.timing),
      storage_("storage", config.geometry.size_bytes, eclk_, MemoryTiming{0, 0, 0}),
      storage_link_("storage_link"),
      regs_("regs", eclk_, sdram_, config.register_latency_cycles) {
    if (config_.burst_bytes == 0)
        throw std::invalid_argument("emif: burst_bytes must be > 0");
    storage_link_.bind(storage_.in);
    data.register_b_transport(this, &Emif::transport);
    data.register_transport_dbg(this, &Emif::transport_dbg);
    data.register_get_direct_mem_ptr(this, &Emif::get_direct_mem_ptr);

    SC_METHOD(arbitrate);
    sensitive << arbitrate_event_;
    dont_initialize();
    SC_METHOD(complete);
    sensitive << complete_event_;
    dont_initialize();
}

bool Emif::in_window(uint64_t offset, uint64_t bytes) const {
    return bytes > 0 && offset < sdram_.geometry().size_bytes &&
           bytes <= sdram_.geometry().size_bytes - offset;
}

uint64_t Emif::elapsed_cycles() const {
    return eclk_.cycle_at(sc_core::sc_time_stamp());
}

double Emif::utilization() const {
    const uint64_t elapsed = elapsed_cycles();
    if (elapsed == 0)
        return 0.0;
    uint64_t busy = 0;
    for (const EmifMasterStats& s : stats_)
        busy += s.busy_cycles;
    return static_cast<double>(busy) / elapsed;
}

BurstCompletion Emif::serve(const BurstRequest& request, uint64_t arrival_cycle) {
    BurstCompletion c;
    c.request = request;
    c.arrival_cycle = arrival_cycle;
    c.sdram = sdram_.access(arrival_cycle, request.offset, request.bytes, request.is_read);
    c.start_cycle = c.sdram.start_cycle;
    c.end_cycle = c.sdram.end_cycle;
    if (request.data != nullptr) {
        if (request.is_read) {
            storage_.read(request.offset, request.data, request.bytes);
        } else {
            storage_.write(request.offset, request.data, request.bytes);
        }
    }
    account(request.master, request.is_read, request.bytes, arrival_cycle, c.start_cycle,
            c.end_cycle);
    return c;
}

void Emif::account(MasterKind master, bool is_read, uint32_t bytes, uint64_t arrival_cycle,
                   uint64_t start_cycle, uint64_t end_cycle) {
    EmifMasterStats& s = stats_[static_cast<size_t>(master)];
    ++s.bursts;
    (is_read ? s.bytes_read : s.bytes_written) += bytes;
    s.busy_cycles += end_cycle - start_cycle;
    const uint64_t latency = end_cycle - arrival_cycle;
    s.latency_sum_cycles += latency;
    s.latency_max_cycles = std::max(s.latency_max_cycles, latency);
}

bool Emif::submit_burst(const BurstRequest& request, BurstCallback done) {
    if (!in_window(request.offset, request.bytes)) {
        ++stats_[static_cast<size_t>(request.master)].errors;
        return false;
    }
    const uint64_t now = eclk_.next_cycle_at_or_after(sc_core::sc_time_stamp());
    pending_.push_back({request, std::move(done), now, sequence_++});
    // A delta later, so every master that asks in this time step competes in one decision.
    if (!in_flight_)
        arbitrate_event_.notify(sc_core::SC_ZERO_TIME);
    return true;
}

BurstCompletion Emif::transfer_burst(const BurstRequest& request) {
    sc_core::sc_event done_event;
    BurstCompletion result;
    // Immediate notification: the thread resumes in the completion's own delta, so its next
    // burst joins the same arbitration as every other pending one. A delayed notification
    // would hand the bus to a waiting lower-priority burst every other time.
    const bool ok = submit_burst(request, [&](const BurstCompletion& c) {
        result = c;
        done_event.notify();
    });
    if (!ok)
        throw std::out_of_range("emif: burst outside CE0");
    sc_core::wait(done_event);
    return result;
}

void Emif::arbitrate() {
    if (in_flight_ || pending_.empty())
        return;
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const uint64_t now_cycle = eclk_.next_cycle_at_or_after(now);
    // The bus may be reserved by a b_transport access; decide when it frees up, so requests
    // arriving meanwhile still compete by priority.
    if (sdram_.busy_until() > now_cycle) {
        arbitrate_event_.notify(eclk_.time_of_cycle(sdram_.busy_until()) - now);
        return;
    }
    auto best = pending_.begin();
    if (config_.arbitration == EmifArbitration::kPriority) {
        for (auto it = pending_.begin(); it != pending_.end(); ++it) {
            if (it->request.priority < best->request.priority)
                best = it;
        }
    }
    Pending p = std::move(*best);
    pending_.erase(best);
    in_flight_completion_ = serve(p.request, p.arrival_cycle);
    in_flight_done_ = std::move(p.done);
    in_flight_ = true;
    complete_event_.notify(eclk_.time_of_cycle(in_flight_completion_.end_cycle) - now);
}

void Emif::complete() {
    in_flight_ = false;
    BurstCallback done = std::move(in_flight_done_);
    in_flight_done_ = nullptr;
    if (done)
        done(in_flight_completion_);
    if (!pending_.empty())
        arbitrate_event_.notify(sc_core::SC_ZERO_TIME);
}

void Emif::transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    const MasterKind master = master_of(tx);
    if (!storage_.execute(tx)) {
        ++stats_[static_cast<size_t>(master)].errors;
        return;
    }
    if (tx.get_command() == tlm::TLM_IGNORE_COMMAND)
        return;
    // The data moved above (storage_.execute); what is left is the bus.
    time_chunks(master, tx.get_address(), tx.get_data_length(), tx.is_read(), delay);
    tx.set_dmi_allowed(true);
}

bool Emif::time_access(MasterKind master, uint64_t offset, uint64_t length, bool is_read,
                       sc_core::sc_time& delay) {
    if (!in_window(offset, length)) {
        ++stats_[static_cast<size_t>(master)].errors;
        return false;
    }
    time_chunks(master, offset, length, is_read, delay);
    return true;
}

void Emif::time_chunks(MasterKind master, uint64_t offset, uint64_t length, bool is_read,
                       sc_core::sc_time& delay) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const uint64_t arrival = eclk_.next_cycle_at_or_after(now + delay);
    // Split at burst-size boundaries: a cache line fill is one burst, a long CPU copy many;
    // after the first chunk every chunk starts on a boundary. The chunks are timed and
    // counted only, as serve() would for timing-only requests, without a BurstCompletion
    // each: this runs for every line fill and EDMA write.
    const SdramRun run = sdram_.time_run(arrival, offset, length, config_.burst_bytes, is_read);
    // Per chunk, account() would add the chunk's span to the busy cycles and its end minus
    // its arrival (the previous chunk's end) to the latency sum: the sums telescope. Only the
    // first chunk carries the queueing; that keeps per-burst latencies comparable across
    // masters.
    EmifMasterStats& s = stats_[static_cast<size_t>(master)];
    s.bursts += run.bursts;
    (is_read ? s.bytes_read : s.bytes_written) += length;
    s.busy_cycles += run.busy_cycles;
    s.latency_sum_cycles += run.end_cycle - arrival;
    s.latency_max_cycles = std::max(s.latency_max_cycles, run.max_latency_cycles);
    // The annotation covers the whole access.
    delay = eclk_.time_of_cycle(run.end_cycle) - now;
}

unsigned int Emif::transport_dbg(tlm::tlm_generic_payload& tx) {
    return storage_.transport_dbg(tx);
}

bool Emif::get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
    // DMI bypasses arbitration: for loaders, checkers and masters that charge their time
    // through submit_burst(); the latency hint is one row-hit 8-byte read.
    if (!storage_.get_direct_mem_ptr(tx, dmi))
        return false;
    dmi.set_read_latency(eclk_.duration(sdram_.timing().cas_latency + 1));
    dmi.set_write_latency(eclk_.duration(1));
    return true;
}

nlohmann::json Emif::stats_json() const {
    nlohmann::json j;
    const uint64_t elapsed = elapsed_cycles();
    j["elapsed_cycles"] = elapsed;
    j["utilization"] = utilization();
    nlohmann::json masters = nlohmann::json::object();
    for (size_t k = 0; k < stats_.size(); ++k) {
        const EmifMasterStats& s = stats_[k];
        if (s.bursts == 0 && s.errors == 0)
            continue;
        masters[master_kind_name(static_cast<MasterKind>(k))] = {
            {"bursts", s.bursts},
            {"bytes_read", s.bytes_read},
            {"bytes_written", s.bytes_written},
            {"busy_cycles", s.busy_cycles},
            {"utilization", s.utilization(elapsed)},
            {"mean_latency_cycles", s.mean_latency_cycles()},
            {"max_latency_cycles", s.latency_max_cycles},
            {"errors", s.errors}};
    }
    j["masters"] = masters;
    const SdramStats& d = sdram_.stats();
    j["sdram"] = {{"bursts", d.bursts},           {"row_hits", d.row_hits},
                  {"row_idle", d.row_idle},       {"row_conflicts", d.row_conflicts},
                  {"refreshes", d.refreshes},     {"refresh_cycles", d.refresh_cycles},
                  {"data_cycles", d.data_cycles}, {"busy_cycles", d.busy_cycles}};
    return j;
}

}  // namespace dm642
