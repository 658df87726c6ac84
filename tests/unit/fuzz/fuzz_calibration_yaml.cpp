// libFuzzer target: the project's calibration YAML parser. Any text either parses or throws
// InputError (exit 2 in the CLI); any other exception or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kernels/calibration.h"
#include "kernels/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const dm642::StereoCalibration c = dm642::parse_calibration_yaml(text, "fuzz.yaml");
        // What parses must also serialise: the writer sees only validated values.
        (void)dm642::calibration_to_yaml(c);
    } catch (const dm642::InputError&) {
    }
    return 0;
}
