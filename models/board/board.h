// The DM642 stereo board: the one place that builds every model from a Config, maps each
// target on the system Bus per models/board/address_map.h and wires the event lines.
//
//   left/right camera -> TVP5150 (BT.656) -> VP0 / VP1 (VP2 idle) --events--> EDMA
//   C64x core -> L2 controller -> Bus <- EDMA (TC), and Bus -> EMIF (CE0 SDRAM), L2 SRAM,
//   peripheral registers, VP FIFO windows. The EMIF arbitrates all SDRAM traffic.
//   EDMA_INT, TINT0..2, VINT0..2 -> interrupt selector -> core (IFR) -> DSP/BIOS HWIs.
//
// Nothing is programmed beyond reset values, the EMIF/L2 boot state the models encode, and
// DSP/BIOS's own CLK timer start: video port capture and EDMA PaRAM are the firmware's job
// (or a test's), as on the real board.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "models/board/address_map.h"
#include "models/board/fault_injector.h"
#include "models/c64x/core.h"
#include "models/cache/l2_controller.h"
#include "models/core/bus.h"
#include "models/core/clock.h"
#include "models/core/master_id.h"
#include "models/core/memory.h"
#include "models/dspbios/os.h"
#include "models/edma/edma.h"
#include "models/emif/emif.h"
#include "models/emif/traffic.h"
#include "models/intc/interrupt_selector.h"
#include "models/timer/timer.h"
#include "models/tvp5150/camera.h"
#include "models/vport/video_port.h"

namespace dm642 {

class Config;

// Lets other bus masters (EDMA, QDMA, test ports) reach L2 SRAM through the Bus: the L2
// controller's own target socket is taken by the core, and a TLM target socket binds to one
// initiator only. Forwards unchanged (the Bus maps it at 0, so offsets are addresses).
class L2BusPort : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<L2BusPort> in;
    L2BusPort(sc_core::sc_module_name name, L2Controller& l2);

private:
    void transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);
    L2Controller& l2_;
};

class Board : public sc_core::sc_module {
public:
    static constexpr unsigned kCameras = 2;  // 0 = left -> VP0, 1 = right -> VP1
    static constexpr unsigned kVideoPorts = 3;
    static constexpr unsigned kTimers = 3;
    // The peripheral configuration bus clock that times VP and selector register accesses:
    // CPU / 4 (assumption: not found in the sources; 150 MHz at 600 MHz).
    static constexpr uint64_t kPeripheralClockDivider = 4;

    struct Options {
        // Per camera; unset = camera_timing_from(config) with frames = run.frames.
        std::array<std::optional<CameraTiming>, kCameras> camera_timing;
        // Build the DSP/BIOS layer (it owns timer 0 and starts the CLK tick at t = 0). Off for
        // benches that only need the data path, so a run can end when the cameras stop.
        bool with_os = true;
        // Background EMIF traffic (the scenario's traffic CSV) as master kTraffic; no master
        // is built when empty. Priority 0 = urgent .. 3 = low.
        std::vector<TrafficRequest> traffic;
        uint8_t traffic_priority = 3;
        // Faults injected on the board (fault_injector.h); the video-input monitor runs
        // with or without them.
        std::vector<BoardFault> faults;
        // EdmaConfig::run_ahead (a simulation speed-up with identical results; tests turn it
        // off to compare).
        bool edma_run_ahead = true;
    };

    // A bus master port for tests and loaders: transactions enter the Bus like the EDMA's.
    tlm_utils::simple_initiator_socket<Board> debug_port;

    // Throws what the models throw for bad parameters (std::invalid_argument) and
    // std::logic_error if two windows overlap.
    Board(sc_core::sc_module_name name, const Config& config, const Options& options);
    Board(sc_core::sc_module_name name, const Config& config);
    ~Board() override;

    // Frame source of camera i; call before sc_start. Without one the camera sends nothing.
    void set_frame_source(unsigned camera, Tvp5150Camera::FrameProvider frames);

    // --- Clock domains
    const ClockDomain& cpu_clock() const { return cpu_clock_; }
    const ClockDomain& edma_clock() const { return edma_clock_; }
    const ClockDomain& peripheral_clock() const { return peripheral_clock_; }
    const ClockDomain& emif_clock() const { return emif_->clock(); }
    const ClockDomain& video_clock() const { return camera_[0]->byte_clock(); }

    // --- Models
    Bus& bus() { return bus_; }
    Emif& emif() { return *emif_; }
    Memory& sdram() { return emif_->storage(); }
    L2Controller& l2() { return *l2_; }
    Edma& edma() { return *edma_; }
    VideoPort& vport(unsigned i) { return *vport_.at(i); }
    Tvp5150Camera& camera(unsigned i) { return *camera_.at(i); }
    Timer& timer(unsigned i) { return *timer_.at(i); }
    InterruptSelector& intc() { return *intc_; }
    C64xCore& cpu() { return *cpu_; }
    // Throws std::logic_error when the board was built with_os = false.
    Os& os();
    bool has_os() const { return os_ != nullptr; }
    // nullptr when Options::traffic was empty.
    EmifTrafficMaster* traffic() { return traffic_.get(); }
    // Sits on every camera's BT.656 wire and every port's EDMA event lines.
    FaultInjector& faults() { return *faults_; }

    // --- Address map
    struct MappedRegion {
        const AddressRegion* region;
        uint64_t base;
        uint64_t size;  // as mapped for this configuration
    };
    const std::vector<MappedRegion>& address_map() const { return mapped_; }
    // One line per mapped window: name, base, end, size, model (the table of board.md).
    void dump_address_map(std::ostream& out) const;
    std::string address_map_text() const;

    // Accesses through debug_port (bus decoding included). `debug_read` is untimed
    // (transport_dbg) and returns the byte count; `transport` is a timed b_transport whose
    // delay the caller accounts for; both set the payload's response status.
    unsigned debug_read(uint64_t address, void* data, unsigned length,
                        tlm::tlm_response_status* status = nullptr);
    unsigned debug_write(uint64_t address, const void* data, unsigned length,
                         tlm::tlm_response_status* status = nullptr);
    // `master` marks the transaction for the EMIF's arbitration and statistics (the
    // firmware's L2 line fills use MasterKind::kL2Cache).
    tlm::tlm_response_status transport(tlm::tlm_command cmd, uint64_t address, void* data,
                                       unsigned length, sc_core::sc_time& delay,
                                       MasterKind master = MasterKind::kCpu);
    // A timing-only read of `length` bytes at `address` for the L2 controller's line fills:
    // the EMIF times and counts it as the read transport() would make (Emif::time_access),
    // and no bytes move. TLM_ADDRESS_ERROR_RESPONSE unless the range lies in the SDRAM.
    tlm::tlm_response_status time_line_fill(uint64_t address, unsigned length,
                                            sc_core::sc_time& delay);

private:
    // Binds the next Bus output to `target` and maps the region there.
    template <typename Socket>
    void map(RegionId id, uint64_t size, Socket& target) {
        bus_.out.bind(target);
        map_bound(id, size);
    }
    void map_bound(RegionId id, uint64_t size);
    void wire_events();

    ClockDomain cpu_clock_;
    ClockDomain edma_clock_;
    ClockDomain peripheral_clock_;
    Bus bus_;
    std::unique_ptr<Emif> emif_;
    std::unique_ptr<L2Controller> l2_;
    std::unique_ptr<L2BusPort> l2_port_;
    std::unique_ptr<Edma> edma_;
    std::unique_ptr<InterruptSelector> intc_;
    std::array<std::unique_ptr<Timer>, kTimers> timer_;
    std::array<std::unique_ptr<VideoPort>, kVideoPorts> vport_;
    std::array<std::unique_ptr<Tvp5150Camera>, kCameras> camera_;
    std::array<Tvp5150Camera::FrameProvider, kCameras> frame_source_;
    std::unique_ptr<C64xCore> cpu_;
    std::unique_ptr<Os> os_;
    std::unique_ptr<EmifTrafficMaster> traffic_;
    std::unique_ptr<FaultInjector> faults_;
    // transport()'s payload, reused: the firmware's line fills call it ~200 000 times a run.
    // A nested call (a target that calls back into the board) takes a local payload instead.
    tlm::tlm_generic_payload transport_tx_;
    MasterIdExtension* transport_id_ = nullptr;  // owned (and freed) by transport_tx_
    bool transport_busy_ = false;
    std::vector<MappedRegion> mapped_;
    unsigned next_target_ = 0;
};

}  // namespace dm642
