#include "tb/run/raw_source.h"

#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kernels/errors.h"

namespace dm642 {

Tvp5150Camera::RawProvider raw_capture_source(const Scenario& scenario, unsigned camera) {
    // (file, frames in it) in order; the loader checked that every size is a multiple.
    auto files = std::make_shared<std::vector<std::pair<std::string, uint64_t>>>();
    for (const std::string& path : scenario.frames.bt656_files.at(camera)) {
        std::ifstream in(path, std::ios::binary | std::ios::ate);
        if (!in)
            throw InputError(path + ": frames.bt656: cannot open the capture");
        files->emplace_back(path, static_cast<uint64_t>(in.tellg()) / kBt656FrameBytes);
    }
    const uint64_t distinct = scenario.frames.distinct;
    return [files, distinct](uint64_t k) -> std::vector<uint8_t> {
        uint64_t slot = distinct == 0 ? 0 : k % distinct;
        for (const auto& [path, frames] : *files) {
            if (slot >= frames) {
                slot -= frames;
                continue;
            }
            std::vector<uint8_t> bytes(kBt656FrameBytes);
            std::ifstream in(path, std::ios::binary);
            in.seekg(static_cast<std::streamoff>(slot * kBt656FrameBytes));
            in.read(reinterpret_cast<char*>(bytes.data()),
                    static_cast<std::streamsize>(bytes.size()));
            if (!in)
                throw InputError(path + ": frames.bt656: cannot read frame slot " +
                                 std::to_string(slot) + " (file changed since loading?)");
            return bytes;
        }
        return {};  // no frames at all: the camera's stream ends
    };
}

}  // namespace dm642
