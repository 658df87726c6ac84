#include "models/board/board.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "models/core/params.h"
#include "models/core/payload.h"

namespace dm642 {

L2BusPort::L2BusPort(sc_core::sc_module_name name, L2Controller& l2)
    : sc_core::sc_module(name), in("in"), l2_(l2) {
    in.register_b_transport(this, &L2BusPort::transport);
    in.register_transport_dbg(this, &L2BusPort::transport_dbg);
    in.register_get_direct_mem_ptr(this, &L2BusPort::get_direct_mem_ptr);
}

void L2BusPort::transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    l2_.transport(tx, delay);
}

unsigned int L2BusPort::transport_dbg(tlm::tlm_generic_payload& tx) {
    return l2_.transport_dbg(tx);
}

bool L2BusPort::get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
    return l2_.get_direct_mem_ptr(tx, dmi);
}

namespace {

uint64_t cpu_hz(const Config& config) {
    return mhz_to_hz(config.get_double("cpu.clock_mhz"));
}

}  // namespace

Board::Board(sc_core::sc_module_name name, const Config& config) : Board(name, config, Options{}) {}

Board::Board(sc_core::sc_module_name name, const Config& config, const Options& options)
    : sc_core::sc_module(name),
      debug_port("debug_port"),
      cpu_clock_("cpu", cpu_hz(config)),
      edma_clock_("edma", EdmaConfig::from_config(config).clock_hz),
      peripheral_clock_("cfgbus", cpu_hz(config) / kPeripheralClockDivider),
      bus_("bus") {
    check_time_resolution();

    emif_ = std::make_unique<Emif>("emif", EmifConfig::from(config));
    l2_ = std::make_unique<L2Controller>("l2", L2Config::from(config));
    EdmaConfig edma_config = EdmaConfig::from_config(config);
    edma_config.run_ahead = options.edma_run_ahead;
    edma_ = std::make_unique<Edma>("edma", edma_clock_, edma_config);
    intc_ = std::make_unique<InterruptSelector>("intc", peripheral_clock_);
    for (unsigned i = 0; i < kTimers; ++i)
        timer_[i] = std::make_unique<Timer>(("timer" + std::to_string(i)).c_str(), cpu_clock_);
    for (unsigned i = 0; i < kVideoPorts; ++i) {
        vport_[i] =
            std::make_unique<VideoPort>(("vp" + std::to_string(i)).c_str(), peripheral_clock_,
                                        VideoPort::Settings::from_config(config, i));
    }
    const auto run_frames = static_cast<uint64_t>(config.get_int("run.frames"));
    for (unsigned i = 0; i < kCameras; ++i) {
        CameraTiming timing;
        if (options.camera_timing[i]) {
            timing = *options.camera_timing[i];
        } else {
            timing = camera_timing_from(config, i == 1);
            timing.frames = run_frames;
        }
        // The provider is looked up at every frame so set_frame_source() may come after
        // construction; an empty image ends the camera's stream.
        camera_[i] = std::make_unique<Tvp5150Camera>(
            i == 0 ? "camera_left" : "camera_right", timing,
            [this, i](uint64_t k) { return frame_source_[i] ? frame_source_[i](k) : cv::Mat(); });
        // At field level the port takes nothing from when a line inside a field arrives.
        camera_[i]->set_line_batching(config.get_string("run.fidelity") == "field");
    }
    cpu_ = std::make_unique<C64xCore>("cpu", cpu_clock_);
    if (options.with_os)
        os_ = std::make_unique<Os>("os", *cpu_, *timer_[0], OsParams::from_config(config));
    // The traffic master uses the EMIF's burst API directly (no address decoding: its trace
    // holds SDRAM offsets), so it competes with the EDMA at burst granularity by priority.
    if (!options.traffic.empty()) {
        traffic_ = std::make_unique<EmifTrafficMaster>("traffic", *emif_, options.traffic,
                                                       options.traffic_priority);
    }

    // The injector binds each camera to its port through itself; without cameras' faults it
    // only forwards and watches.
    std::vector<unsigned> capture_channels;
    for (unsigned p = 0; p < kCameras; ++p)
        capture_channels.insert(capture_channels.end(), kVpEdmaEvent[p], kVpEdmaEvent[p] + 3);
    faults_ = std::make_unique<FaultInjector>(
        "faults", options.faults, std::array<Tvp5150Camera*, 2>{camera_[0].get(), camera_[1].get()},
        std::array<VideoPort*, 3>{vport_[0].get(), vport_[1].get(), vport_[2].get()}, *edma_,
        *emif_, capture_channels);

    // Masters: the core reaches everything through its L2 controller (SRAM and cache inside,
    // the rest forwarded on `ext`); the EDMA's TC and the debug port enter the Bus directly.
    cpu_->out.bind(l2_->in);
    l2_->ext.bind(bus_.in);
    edma_->out.bind(bus_.in);
    debug_port.bind(bus_.in);

    // Targets in address-map order.
    const uint64_t sram = l2_->config().sram_bytes();
    if (sram > 0) {
        // Only with SRAM: an unbound port would fail elaboration.
        l2_port_ = std::make_unique<L2BusPort>("l2_bus_port", *l2_);
        map(RegionId::kL2Sram, sram, l2_port_->in);
    }
    map(RegionId::kEmifRegisters, address_region(RegionId::kEmifRegisters).size,
        emif_->registers().in);
    map(RegionId::kCacheRegisters, address_region(RegionId::kCacheRegisters).size,
        l2_->registers().in);
    map(RegionId::kTimer0, Timer::kWindowBytes, timer_[0]->in);
    map(RegionId::kTimer1, Timer::kWindowBytes, timer_[1]->in);
    map(RegionId::kInterruptSelector, InterruptSelector::kWindowBytes, intc_->in);
    map(RegionId::kEdma, edma_reg::kWindowBytes, edma_->in);
    map(RegionId::kTimer2, Timer::kWindowBytes, timer_[2]->in);
    for (unsigned i = 0; i < kVideoPorts; ++i) {
        map(static_cast<RegionId>(static_cast<unsigned>(RegionId::kVp0Registers) + i),
            vp::kRegisterWindowBytes, vport_[i]->in);
    }
    map(RegionId::kQdma, edma_reg::kQdmaWindowBytes, edma_->qdma.in);
    for (unsigned i = 0; i < kVideoPorts; ++i) {
        map(static_cast<RegionId>(static_cast<unsigned>(RegionId::kVp0Fifo) + i),
            vp::kFifoWindowBytes, vport_[i]->fifo_in);
    }
    const uint64_t sdram_bytes = emif_->sdram().geometry().size_bytes;
    if (sdram_bytes > address_region(RegionId::kSdramCe0).size)
        throw std::invalid_argument("board: sdram.size_mb exceeds the 256 MiB CE0 space");
    map(RegionId::kSdramCe0, sdram_bytes, emif_->data);
    // The EDMA's run-ahead: the memories and the FIFO windows take a burst at its annotated
    // time (the ports wake themselves for what a read changes); register windows do not.
    if (sram > 0)
        edma_->allow_run_ahead(address_region(RegionId::kL2Sram).base, sram);
    for (unsigned i = 0; i < kVideoPorts; ++i) {
        edma_->allow_run_ahead(
            address_region(static_cast<RegionId>(static_cast<unsigned>(RegionId::kVp0Fifo) + i))
                .base,
            vp::kFifoWindowBytes);
    }
    edma_->allow_run_ahead(address_region(RegionId::kSdramCe0).base, sdram_bytes);

    wire_events();
    transport_id_ = new MasterIdExtension;
    transport_tx_.set_extension(transport_id_);
}

Board::~Board() = default;

void Board::map_bound(RegionId id, uint64_t size) {
    const AddressRegion& r = address_region(id);
    if (size > r.size)
        throw std::logic_error(std::string("board: ") + r.name + " larger than its window");
    bus_.map(r.base, size, next_target_++, r.name);
    mapped_.push_back({&r, r.base, size});
}

void Board::wire_events() {
    for (unsigned p = 0; p < kVideoPorts; ++p) {
        for (unsigned k = 0; k < 3; ++k)
            vport_[p]->edma_event[k].bind(faults_->event_gate(p), kVpEdmaEvent[p][k]);
        vport_[p]->irq.bind(*intc_, kVpIrqEvent[p]);
    }
    for (unsigned t = 0; t < kTimers; ++t) {
        timer_[t]->tint.bind(*intc_, kTimerIrqEvent[t]);
        timer_[t]->tint_edma.bind(*edma_, kTimerEdmaEvent[t]);
    }
    edma_->irq.bind(*intc_, kEdmaIrqEvent);
    intc_->bind_cpu(*cpu_);
}

void Board::set_frame_source(unsigned camera, Tvp5150Camera::FrameProvider frames) {
    frame_source_.at(camera) = std::move(frames);
}

Os& Board::os() {
    if (!os_)
        throw std::logic_error("board: built without the DSP/BIOS layer");
    return *os_;
}

void Board::dump_address_map(std::ostream& out) const {
    char line[256];
    std::snprintf(line, sizeof line, "%-12s %-10s %-10s %-10s %s\n", "region", "base", "end",
                  "size", "model");
    out << line;
    for (const MappedRegion& m : mapped_) {
        std::snprintf(line, sizeof line, "%-12s 0x%08llX 0x%08llX 0x%08llX %s\n", m.region->name,
                      static_cast<unsigned long long>(m.base),
                      static_cast<unsigned long long>(m.base + m.size - 1),
                      static_cast<unsigned long long>(m.size), m.region->model);
        out << line;
    }
}

std::string Board::address_map_text() const {
    std::ostringstream s;
    dump_address_map(s);
    return s.str();
}

unsigned Board::debug_read(uint64_t address, void* data, unsigned length,
                           tlm::tlm_response_status* status) {
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_READ_COMMAND, address, data, length);
    const unsigned n = debug_port->transport_dbg(tx);
    if (status != nullptr)
        *status = tx.get_response_status();
    return n;
}

unsigned Board::debug_write(uint64_t address, const void* data, unsigned length,
                            tlm::tlm_response_status* status) {
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_WRITE_COMMAND, address, const_cast<void*>(data), length);
    const unsigned n = debug_port->transport_dbg(tx);
    if (status != nullptr)
        *status = tx.get_response_status();
    return n;
}

tlm::tlm_response_status Board::transport(tlm::tlm_command cmd, uint64_t address, void* data,
                                          unsigned length, sc_core::sc_time& delay,
                                          MasterKind master) {
    if (transport_busy_) {
        tlm::tlm_generic_payload tx;
        prepare_payload(tx, cmd, address, data, length);
        MasterIdExtension id;
        id.kind = master;
        tx.set_extension(&id);
        debug_port->b_transport(tx, delay);
        tx.clear_extension(&id);
        return tx.get_response_status();
    }
    transport_busy_ = true;
    prepare_payload(transport_tx_, cmd, address, data, length);
    *transport_id_ = MasterIdExtension{};
    transport_id_->kind = master;
    debug_port->b_transport(transport_tx_, delay);
    transport_busy_ = false;
    return transport_tx_.get_response_status();
}

tlm::tlm_response_status Board::time_line_fill(uint64_t address, unsigned length,
                                               sc_core::sc_time& delay) {
    const uint64_t base = address_region(RegionId::kSdramCe0).base;
    if (address < base)
        return tlm::TLM_ADDRESS_ERROR_RESPONSE;
    return emif_->time_access(MasterKind::kL2Cache, address - base, length, true, delay)
               ? tlm::TLM_OK_RESPONSE
               : tlm::TLM_ADDRESS_ERROR_RESPONSE;
}

}  // namespace dm642
