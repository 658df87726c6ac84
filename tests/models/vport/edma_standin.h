// A minimal EDMA stand-in for the video port benches (the real EDMA model is written in
// parallel): on each capture event it reads `bytes_per_event` from the matching FIFO
// register after a fixed latency and appends the bytes to a per-FIFO destination buffer.
// It models no bus time; it only exercises the event/service protocol and moves real bytes.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <deque>
#include <string>
#include <vector>

#include "models/core/event_line.h"
#include "models/vport/video_port.h"

namespace dm642::test {

class EdmaStandIn : public sc_core::sc_module, public EventReceiver {
public:
    tlm_utils::simple_initiator_socket<EdmaStandIn> out;
    // Bound to the port's register window so the bench elaborates (the board does this).
    tlm_utils::simple_initiator_socket<EdmaStandIn> cfg;

    SC_HAS_PROCESS(EdmaStandIn);
    EdmaStandIn(sc_core::sc_module_name name, VideoPort& port, sc_core::sc_time latency,
                bool enabled)
        : sc_core::sc_module(name),
          out("out"),
          cfg("cfg"),
          port_(port),
          latency_(latency),
          enabled_(enabled) {
        out.bind(port.fifo_in);
        cfg.bind(port.in);
        for (unsigned i = 0; i < 3; ++i) {
            port.edma_event[i].bind(*this, i);
            bytes_per_event[i] = port.fifo_threshold(static_cast<VpFifo>(i));
        }
        SC_THREAD(run);
    }

    void on_event(unsigned fifo) override {
        ++events_seen[fifo];
        event_times[fifo].push_back(sc_core::sc_time_stamp());
        if (!enabled_)
            return;
        queue_.push_back({fifo, sc_core::sc_time_stamp()});
        wake_.notify(sc_core::SC_ZERO_TIME);
    }

    std::array<uint32_t, 3> bytes_per_event{};
    std::array<std::vector<uint8_t>, 3> destination;
    std::array<uint64_t, 3> events_seen{};
    std::array<std::vector<sc_core::sc_time>, 3> event_times;
    std::array<std::vector<sc_core::sc_time>, 3> read_times;  // first (only) read per event
    uint64_t errors = 0;
    sc_core::sc_time max_service_delay = sc_core::SC_ZERO_TIME;

private:
    struct Pending {
        unsigned fifo;
        sc_core::sc_time at;
    };

    void run() {
        static constexpr uint64_t kRegister[3] = {vp::kYsrca, vp::kCbsrca, vp::kCrsrca};
        for (;;) {
            while (queue_.empty())
                wait(wake_);
            const Pending p = queue_.front();
            queue_.pop_front();
            const sc_core::sc_time due = p.at + latency_;
            if (due > sc_core::sc_time_stamp())
                wait(due - sc_core::sc_time_stamp());
            if (sc_core::sc_time_stamp() - p.at > max_service_delay) {
                max_service_delay = sc_core::sc_time_stamp() - p.at;
            }
            std::vector<uint8_t>& dst = destination[p.fifo];
            const size_t at = dst.size();
            dst.resize(at + bytes_per_event[p.fifo]);
            tlm::tlm_generic_payload tx;
            tx.set_command(tlm::TLM_READ_COMMAND);
            tx.set_address(kRegister[p.fifo]);
            tx.set_data_ptr(dst.data() + at);
            tx.set_data_length(bytes_per_event[p.fifo]);
            tx.set_streaming_width(8);  // fixed FIFO address, doubleword beats
            sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
            read_times[p.fifo].push_back(sc_core::sc_time_stamp());
            out->b_transport(tx, delay);
            if (!tx.is_response_ok())
                ++errors;
        }
    }

    VideoPort& port_;
    sc_core::sc_time latency_;
    bool enabled_;
    std::deque<Pending> queue_;
    sc_core::sc_event wake_;
};

}  // namespace dm642::test
