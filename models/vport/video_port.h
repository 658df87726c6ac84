// DM642 video port, capture channel A in 8-bit BT.656 mode (dm642-facts.md 5). It parses
// the EAV/SAV codes of each line (uncorrectable protection-bit errors -> VPIS.SERRA),
// selects the field(s) to capture, applies the optional 1/2 horizontal scaling, and fills the
// Y/Cb/Cr FIFOs. The FIFO level is a function of time at the 27 MHz byte clock: a line's
// bytes are scheduled when the line starts, and the model computes exactly when a threshold
// or an overrun is reached and wakes one sc_event at that time (no per-byte events).
//
// Two TLM targets: `in` (Peripheral base) is the register window at 0x01C40000 + 0x4000 * n;
// `fifo_in` is the FIFO data window at 0x74000000 + 0x04000000 * n (YSRCA +0, CBSRCA +8,
// CRSRCA +0x10), read by the EDMA. Both are mapped by the board.
#pragma once

#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/core/clock.h"
#include "models/core/event_line.h"
#include "models/core/peripheral.h"
#include "models/core/register.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/bt656_sink.h"
#include "models/vport/byte_queue.h"

namespace dm642 {

class Config;

// Address map and EDMA event numbers per port (dm642-facts.md 5, S6 csl_vphal.h, csl_edma.h).
struct VideoPortMap {
    uint64_t reg_base;
    uint64_t fifo_base_a;
    unsigned edma_event_y;
    unsigned edma_event_cb;
    unsigned edma_event_cr;
};
inline constexpr VideoPortMap kVideoPortMap[3] = {
    {0x01C40000, 0x74000000, 16, 17, 18},
    {0x01C44000, 0x78000000, 56, 57, 58},
    {0x01C48000, 0x7C000000, 59, 60, 61},
};

namespace vp {
// Register offsets from the port's register base.
constexpr uint32_t kVpctl = 0x000;
constexpr uint32_t kVpstat = 0x004;
constexpr uint32_t kVpie = 0x008;
constexpr uint32_t kVpis = 0x00C;
constexpr uint32_t kVcastat = 0x100;
constexpr uint32_t kVcactl = 0x104;
constexpr uint32_t kVcastrt1 = 0x108;
constexpr uint32_t kVcastop1 = 0x10C;
constexpr uint32_t kVcastrt2 = 0x110;
constexpr uint32_t kVcastop2 = 0x114;
constexpr uint32_t kVcavint = 0x118;
constexpr uint32_t kVcathrld = 0x11C;
constexpr uint32_t kVcaevtct = 0x120;
constexpr uint64_t kRegisterWindowBytes = 0x4000;
// FIFO data window (channel A): YSRCA, CBSRCA, CRSRCA.
constexpr uint32_t kYsrca = 0x00;
constexpr uint32_t kCbsrca = 0x08;
constexpr uint32_t kCrsrca = 0x10;
constexpr uint64_t kFifoWindowBytes = 0x18;

// VPIS / VPIE bits (S12 p.57, S6); VPIE bit 0 is the global enable VIE (assumption).
constexpr uint32_t kVie = 1u << 0;
constexpr uint32_t kCovra = 1u << 1;
constexpr uint32_t kCcmpa = 1u << 2;
constexpr uint32_t kSerra = 1u << 3;
// VCASTAT (S12 p.112).
constexpr uint32_t kFrmc = 1u << 30;
constexpr uint32_t kF2c = 1u << 29;
constexpr uint32_t kF1c = 1u << 28;
// VCACTL: RSTCH bit 31 (TI mini-driver); the other positions are assumptions (docs).
constexpr uint32_t kCmodeMask = 0x7;  // 0 = BT656B (8-bit BT.656), the only mode modelled
constexpr uint32_t kCon = 1u << 3;
constexpr uint32_t kFrame = 1u << 4;
constexpr uint32_t kCf2 = 1u << 5;
constexpr uint32_t kCf1 = 1u << 6;
constexpr uint32_t kScale = 1u << 10;
constexpr uint32_t kVcen = 1u << 15;
constexpr uint32_t kBlkcap = 1u << 30;
constexpr uint32_t kRstch = 1u << 31;
}  // namespace vp

enum class VpFifo : unsigned { kY = 0, kCb = 1, kCr = 2 };

class VideoPort : public Peripheral, public Bt656Sink {
public:
    // The FIFO data window, read by the EDMA: a read pops bytes in order whatever its
    // streaming width; writes are command errors.
    tlm_utils::simple_target_socket<VideoPort> fifo_in;
    // EDMA synchronisation events (YA, CbA, CrA) and the port's CPU interrupt.
    std::array<EventLine, 3> edma_event;
    EventLine irq;

    struct Settings {
        unsigned port = 0;           // 0..2: VP0..VP2 (names and events only)
        uint32_t fifo_bytes = 5120;  // vp.fifo_bytes; split Y:Cb:Cr = 2:1:1
        // run.fidelity=field: captured bytes enter the FIFOs at once, without a room limit,
        // and a field's threshold events are all raised when the field completes (the EDMA
        // joins them into one transfer). No FIFO level over time, so no overrun either.
        bool field_level = false;
        // Tests: after a FIFO read, also compute every FIFO's wake-up candidate afresh and
        // throw std::logic_error if the cached ones would arm another time (reschedule).
        bool check_wake_cache = false;
        // Reads vp.fifo_bytes and run.fidelity.
        static Settings from_config(const Config& config, unsigned port);
    };

    SC_HAS_PROCESS(VideoPort);
    // `bus_clock` times register accesses (the board's peripheral bus clock); the FIFO
    // follows the 27 MHz byte clock.
    VideoPort(sc_core::sc_module_name name, const ClockDomain& bus_clock, Settings settings);

    // Bt656Sink: one BT.656 line whose first byte appears at `start` (must be >= now).
    void on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) override;

    // Programs VCACTL, VCATHRLD, VCAEVTCT from vp.threshold_bytes, vp.scale_half and
    // vp.capture_field, enables capture (continuous) and sets VPIE (VIE, COVRA, CCMPA,
    // SERRA). What firmware would do at start-up; the board or tests call it before sc_start.
    void program_capture(const Config& config);
    struct CaptureSetup {
        uint32_t vcactl = 0;
        uint32_t vcathrld = 0;
        uint32_t vcaevtct = 0;
        uint32_t vpie = 0;
    };
    static CaptureSetup capture_setup(const Config& config);
    void apply(const CaptureSetup& setup);

    // The data window's b_transport, callable directly from unit tests.
    void fifo_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

    // --- Observers for checkers and traces.
    // Called once per EDMA read, at the read's time, with the FIFO's level just before and
    // just after it (the peak and trough of the saw-tooth); for FIFO-fill counter tracks.
    using FillObserver = std::function<void(VpFifo fifo, const sc_core::sc_time& t,
                                            uint32_t level_before, uint32_t level_after)>;
    // Several observers may listen (timeline, waves, report plots), called in the order added.
    void add_fill_observer(FillObserver observer) {
        fill_observers_.push_back(std::move(observer));
    }
    // Replaces every observer with this one.
    void set_fill_observer(FillObserver observer) {
        fill_observers_.clear();
        add_fill_observer(std::move(observer));
    }
    uint32_t fifo_capacity(VpFifo f) const { return fifos_[idx(f)].capacity; }
    uint32_t fifo_threshold(VpFifo f) const { return fifos_[idx(f)].threshold; }
    // Level at time t >= the last processed time (earlier t gives the current level).
    uint32_t fill_level(VpFifo f, const sc_core::sc_time& t) const;
    uint32_t peak_fill(VpFifo f) const;
    uint64_t dropped_bytes(VpFifo f) const { return fifos_[idx(f)].dropped; }
    // Time the first byte was dropped for lack of room (any FIFO / one FIFO).
    std::optional<sc_core::sc_time> first_overrun() const;
    std::optional<sc_core::sc_time> first_overrun(VpFifo f) const;

    struct Stats {
        uint64_t lines_seen = 0;
        uint64_t lines_captured = 0;
        uint64_t sync_errors = 0;      // uncorrectable EAV/SAV codes (SERRA)
        uint64_t corrected_codes = 0;  // single-bit errors corrected
        uint64_t lines_without_sav = 0;
        uint64_t short_lines = 0;  // active data shorter than 1440 bytes (padded black)
        uint64_t fields_captured = 0;
        uint64_t frames_captured = 0;
        uint64_t underflow_bytes = 0;      // EDMA read more than the FIFO held (zeros returned)
        std::array<uint64_t, 3> events{};  // EDMA events raised per FIFO
        std::vector<uint32_t> events_per_field;  // Y events of each completed captured field
        std::vector<sc_core::sc_time> field_complete_times;
        // Start of the first captured line of each captured field (its bytes reach the FIFO
        // from here on; the race probe of run.fidelity=field needs it).
        std::vector<sc_core::sc_time> field_start_times;
    };
    const Stats& stats() const { return stats_; }

    Register vpctl{"VPCTL", vp::kVpctl, 0};
    Register vpstat{"VPSTAT", vp::kVpstat, 0, Access::kReadOnly};
    Register vpie{"VPIE", vp::kVpie, 0};
    Register vpis{"VPIS", vp::kVpis, 0};
    Register vcastat{"VCASTAT", vp::kVcastat, 0};
    Register vcactl{"VCACTL", vp::kVcactl, 0};
    Register vcastrt1{"VCASTRT1", vp::kVcastrt1, 0};
    Register vcastop1{"VCASTOP1", vp::kVcastop1, 0};
    Register vcastrt2{"VCASTRT2", vp::kVcastrt2, 0};
    Register vcastop2{"VCASTOP2", vp::kVcastop2, 0};
    Register vcavint{"VCAVINT", vp::kVcavint, 0};
    Register vcathrld{"VCATHRLD", vp::kVcathrld, 0};
    Register vcaevtct{"VCAEVTCT", vp::kVcaevtct, 0};

private:
    static constexpr uint64_t kNoArrival = ~uint64_t{0};  // Fifo::next_arrival: none scheduled
    // Arrival schedule of `count` consecutive bytes: byte i enters at cycle
    // min(first + i * period, last) (line-end padding arrives with the last real byte).
    struct Segment {
        uint64_t first;
        uint64_t period;
        uint64_t last;
        uint32_t count;
        uint32_t consumed = 0;
        uint64_t arrival(uint64_t i) const {
            const uint64_t c = first + i * period;
            return c < last ? c : last;
        }
    };
    struct Fifo {
        uint32_t capacity = 0;
        uint32_t threshold = 0;
        ByteQueue data;     // accepted bytes, oldest first
        ByteQueue pending;  // scheduled bytes not yet arrived
        std::deque<Segment> schedule;
        // Cycle of the next scheduled byte, kNoArrival if none: advance_fifo() returns at
        // once before it.
        uint64_t next_arrival = kNoArrival;
        uint64_t accepted = 0;  // total bytes accepted
        uint64_t dropped = 0;
        uint32_t peak = 0;
        uint64_t events_issued = 0;
        bool awaiting_service = false;
        std::optional<uint64_t> first_overrun_cycle;
    };
    static unsigned idx(VpFifo f) { return static_cast<unsigned>(f); }

    unsigned int fifo_transport_dbg(tlm::tlm_generic_payload& tx);
    void update();
    void advance(uint64_t cycle, bool raise = true);
    void advance_fifo(Fifo& fifo, uint64_t cycle);
    void raise_events();
    // Arms update_event_ for the earliest cycle at which a FIFO crosses its threshold or
    // drops a byte. reschedule() works out every FIFO's candidate; after a read of one FIFO
    // reschedule_after_read() works out only that one's: the others' are absolute cycles
    // that arrivals do not move (the byte that will not fit, or that completes a block, is
    // the same byte whatever has arrived before it), so they stay valid until a FIFO drops
    // bytes, COVRA changes or the FIFOs are reset or reconfigured (candidates_stale_).
    // `earliest`: the time of the access that changed the FIFOs (the kernel's time, or a
    // decoupled reader's); the wake-up is not armed before it.
    void reschedule();
    void reschedule(const sc_core::sc_time& earliest);
    void reschedule_after_read(unsigned fifo, const sc_core::sc_time& read_time);
    // The FIFO's earliest wake-up cycle, kNoCandidate if it needs none.
    uint64_t wake_candidate(const Fifo& f, bool covr_pending) const;
    void arm_wake_up(const sc_core::sc_time& earliest);
    std::optional<uint64_t> arrival_of_pending(const Fifo& fifo, uint64_t index) const;
    uint64_t pending_arrived_by(const Fifo& fifo, uint64_t cycle) const;
    void set_status(uint32_t bits);
    void update_irq(uint32_t newly_set);
    void start_field(bool field2);
    void complete_field();
    void raise_field_events();
    void capture_line(const uint8_t* active, size_t n_active, uint64_t first_active_cycle);
    void push_line(Fifo& fifo, const uint8_t* bytes, uint32_t count, uint64_t first,
                   uint64_t period, uint64_t last);
    void reset_channel();
    void configure_fifos();

    Settings settings_;
    ClockDomain pixel_clock_{"vp_byte_clock", 27'000'000};
    std::array<Fifo, 3> fifos_;
    sc_core::sc_event update_event_;
    // The absolute time (ps) of update_event_'s pending timed notification, kNotArmed if none.
    static constexpr uint64_t kNotArmed = ~uint64_t{0};
    uint64_t armed_ps_ = kNotArmed;
    static constexpr uint64_t kNoCandidate = ~uint64_t{0};
    std::array<uint64_t, 3> wake_candidates_{kNoCandidate, kNoCandidate, kNoCandidate};
    bool candidates_stale_ = true;
    bool candidates_covr_ = false;  // COVRA when the candidates were worked out
    uint64_t now_cycle_ = 0;        // processed up to this byte clock
    // Field state machine.
    bool in_field_ = false;
    bool field2_ = false;
    bool capturing_ = false;
    bool frame_has_field1_ = false;
    uint32_t field_lines_ = 0;
    uint32_t field_events_start_ = 0;
    std::vector<bt656::TimingCode> line_codes_;  // the current line's, reused line to line
    Stats stats_;
    std::vector<FillObserver> fill_observers_;
};

}  // namespace dm642
