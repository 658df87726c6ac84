// libFuzzer target: the background-traffic CSV parser (time_us,bytes,read|write[,offset]).
#include <cstddef>
#include <cstdint>
#include <string>

#include "kernels/errors.h"
#include "tb/scenario/scenario.h"

#ifndef DM642_FUZZ_SUITE
// The loader links the model libraries, so libsystemc (whose main() needs an sc_main) comes
// along; libFuzzer has its own main and never calls it. The replay build gets it from
// tests/support.
extern "C" int sc_main(int, char**) {
    return 0;
}
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        (void)dm642::parse_traffic_csv(text, "traffic.csv");
    } catch (const dm642::InputError&) {
    }
    return 0;
}
