// Writes a raw BT.656 capture (frames.bt656 of a scenario) with the project's own encoder:
// each image is fitted to PAL exactly as the TVP5150 camera model does (pal_fit.h) and
// encoded to 625 lines of 1728 bytes (bt656.h). traces/bt656 was made with
//   make_bt656_capture traces/bt656/left.bt656 traces/simple/left_09.png
//   make_bt656_capture traces/bt656/right.bt656 traces/simple/right_09.png
// and test_board_bt656 checks that the shipped files are still exactly this output.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>
#include <vector>

#include "models/tvp5150/bt656.h"
#include "models/tvp5150/pal_fit.h"

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: make_bt656_capture OUT.bt656 IMAGE [IMAGE...]\n");
        return 2;
    }
    std::vector<uint8_t> out;
    for (int i = 2; i < argc; ++i) {
        const cv::Mat image = cv::imread(argv[i], cv::IMREAD_COLOR);
        if (image.empty()) {
            std::fprintf(stderr, "%s: cannot read the image\n", argv[i]);
            return 2;
        }
        const std::vector<uint8_t> frame = dm642::bt656::encode_frame(dm642::fit_to_pal(image));
        out.insert(out.end(), frame.begin(), frame.end());
    }
    std::ofstream f(argv[1], std::ios::binary);
    f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
    if (!f) {
        std::fprintf(stderr, "%s: cannot write\n", argv[1]);
        return 2;
    }
    return 0;
}
