// libFuzzer target for the BT.656 decoder (built with -DDM642_FUZZ=ON and clang): any byte
// string must decode without reading past its span, and the report must be consistent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "models/tvp5150/bt656.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    namespace bt = dm642::bt656;
    const bt::DecodedFrame d = bt::decode_frame(data, size);
    if (d.report.lines > static_cast<size_t>(bt::kLinesPerFrame))
        std::abort();
    if (d.frame.y.size() != static_cast<size_t>(bt::kActivePixels) * bt::kActiveLines)
        std::abort();
    if (size < bt::kLineBytes * bt::kLinesPerFrame && !d.report.truncated)
        std::abort();
    for (const bt::TimingCode& c : bt::find_timing_codes(data, size)) {
        if (c.position + 3 >= size)
            std::abort();
    }
    return 0;
}
