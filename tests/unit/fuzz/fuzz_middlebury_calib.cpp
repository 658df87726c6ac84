// libFuzzer target: the Middlebury calib.txt parser (cam0=[f 0 cx; ...], doffs, baseline, ...).
// Any text either parses or throws InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kernels/calibration.h"
#include "kernels/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        (void)dm642::parse_middlebury_calib(text, "calib.txt");
    } catch (const dm642::InputError&) {
    }
    return 0;
}
