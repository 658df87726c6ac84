// libFuzzer target: the scenario loader and the platform configuration built from it (the
// strict YAML + parameter layer), the way `dm642tb run` calls them. The loader reads a file,
// so each input is written to a private scratch directory first; paths inside the scenario
// are relative to it, which keeps the loader's image and glob look-ups inside that folder.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "kernels/errors.h"
#include "tb/scenario/scenario.h"

namespace {

void write_file(const std::string& path, const std::string& bytes) {
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
    }
}

// The scratch folder holds small valid inputs the seeds name (l.pgm, r.pgm, c.txt, t.csv),
// so mutations get past the frame and file checks into timing, faults, platform and expect.
const std::string& scenario_path() {
    static const std::string path = [] {
        namespace fs = std::filesystem;
#ifdef DM642_FUZZ_SCRATCH
        const fs::path dir = DM642_FUZZ_SCRATCH;
#else
        const fs::path dir =
            fs::temp_directory_path() / ("dm642_fuzz_scenario." + std::to_string(::getpid()));
#endif
        fs::create_directories(dir);
        const std::string pgm = "P5\n16 16\n255\n" + std::string(256, '\x80');
        write_file((dir / "l.pgm").string(), pgm);
        write_file((dir / "r.pgm").string(), pgm);
        write_file((dir / "c.txt").string(),
                   "cam0=[20 0 8; 0 20 8; 0 0 1]\ncam1=[20 0 8; 0 20 8; 0 0 1]\nbaseline=60\n");
        write_file((dir / "t.csv").string(), "time_us,bytes,dir\n0,64,read\n10,128,write\n");
        return (dir / "scenario.yaml").string();
    }();
    return path;
}

}  // namespace

#ifndef DM642_FUZZ_SUITE
// The loader links the model libraries, so libsystemc (whose main() needs an sc_main) comes
// along; libFuzzer has its own main and never calls it. The replay build gets it from
// tests/support.
extern "C" int sc_main(int, char**) {
    return 0;
}
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string& path = scenario_path();
    write_file(path, std::string(reinterpret_cast<const char*>(data), size));
    try {
        const dm642::Scenario s = dm642::load_scenario(path);
        (void)dm642::make_run_config(s, {});
        (void)dm642::scenario_to_json(s);
    } catch (const dm642::InputError&) {
    }
    return 0;
}
