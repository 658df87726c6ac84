// Line-granular BT.656 transport between the TVP5150 model and a video port: one call per
// line instead of one event per byte, so a 4 s run costs ~62 500 calls per camera.
#pragma once

#include <systemc>

#include <cstddef>
#include <cstdint>

namespace dm642 {

class Bt656Sink {
public:
    virtual ~Bt656Sink() = default;
    // `bytes` holds one line (normally bt656::kLineBytes) whose first byte appears on the
    // bus at `start` and the following ones at the 27 MHz byte clock. Called at simulated
    // time `start`; the buffer is only valid during the call.
    virtual void on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) = 0;
};

}  // namespace dm642
