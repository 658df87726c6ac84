// The capture set-up the firmware's init writes, computed once from the Config: the video
// port capture words (VideoPort::capture_setup) and, per used FIFO, a ring of linked PaRAM
// entries draining it into SDRAM frame buffers (fixed FIFO source, 2-D destination, array
// synchronised: one threshold block per event, TCINT with TCC = channel, as TI's DM642
// capture example S14 does with a self-link). Plain data, so the firmware can charge its own
// register writes and tests can apply it through the bus.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "models/edma/param.h"
#include "models/vport/video_port.h"

namespace dm642 {

class Config;

struct CaptureFifoPlan {
    unsigned port = 0;              // 0..2
    unsigned component = 0;         // 0 Y, 1 Cb, 2 Cr
    unsigned channel = 0;           // EDMA channel = event number
    uint32_t block_bytes = 0;       // bytes moved per event (the FIFO threshold)
    uint32_t events_per_field = 0;  // FRMCNT + 1
    uint32_t field_bytes = 0;       // block_bytes * events_per_field
    unsigned first_link_entry = 0;  // ring entries first_link_entry .. + buffers - 1
    std::vector<uint32_t> buffers;  // absolute SDRAM addresses, one per ring slot
};

struct CapturePlan {
    VideoPort::CaptureSetup vp_setup;
    std::vector<CaptureFifoPlan> fifos;
    // (entry, value) in write order: the link entries, then each channel entry (a copy of
    // its ring's first entry).
    std::vector<std::pair<unsigned, EdmaParam>> param_writes;
    uint64_t channel_mask = 0;  // for EER and CIER
};

struct CaptureLayout {
    unsigned ports = 2;    // VP0..ports-1
    unsigned buffers = 3;  // ring length per FIFO
    // First buffer address; buffers are packed per FIFO, each rounded up to `align` bytes.
    uint32_t sdram_address = 0x80000000u;
    uint32_t align = 0x1000;
};

// Throws std::invalid_argument when a field does not divide into whole threshold blocks,
// when the ring does not fit the PaRAM link entries, or for 0 buffers / ports outside 1..3.
CapturePlan plan_capture(const Config& config, const CaptureLayout& layout = {});

}  // namespace dm642
