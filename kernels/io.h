// Image loading with errors a user can act on, and writers that never leave a half-written file
// that looks complete: everything goes to a temporary file in the target directory first and is
// renamed into place only once fully written (rename(2) is atomic within one file system).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace dm642 {

// Loads an image as CV_8UC1. Colour (3 or 4 channels) is converted to grey; 16-bit images are
// scaled to 8 bits (value / 257). Throws InputError naming the file and the role ("left",
// "right", ...) when the file is missing, not a regular file, cannot be decoded, is empty, or has
// a pixel type we do not handle (float, 2 channels, ...).
cv::Mat load_grey_image(const std::string& path, const std::string& role);

struct StereoPair {
    cv::Mat left;   // CV_8UC1
    cv::Mat right;  // CV_8UC1, same size as left
};

// cv::imread(path, flags), through a process-wide cache of decoded images once
// enable_image_cache() was called (off by default; not thread-safe). An entry is used only
// while the file's size and modification time are unchanged, and each call returns its own
// copy of the pixels. A sweep enables it and decodes the scenario's images before it forks
// its points, which inherit the decoded images instead of decoding them again
// (docs/performance.md "Sweep throughput"). At most kImageCacheBytes are kept; past that,
// images are decoded on every call.
// load_grey_image goes through the same cache: a validated grey image is kept with its
// checks done, so a forked point's scenario validation neither reads nor decodes the file.
constexpr size_t kImageCacheBytes = size_t{512} << 20;
void enable_image_cache();
cv::Mat read_image(const std::string& path, int flags);
// read_image without the copy when the image comes from the cache: the Mat shares the cached
// pixels, so the caller must not write into them. Every call (and every forked process) then
// sees the same buffer, which is what lets the cameras find encodings prepared ahead
// (EncodedFrameCache::share).
cv::Mat read_image_shared(const std::string& path, int flags);

// Both images of a pair, with a size mismatch reported as an InputError naming both files.
StereoPair load_stereo_pair(const std::string& left_path, const std::string& right_path);

// Atomic writers: "<path>.tmp.<pid>" in the same directory, then rename. On any failure the
// temporary file is removed and an InputError (unwritable location) or std::runtime_error
// (encoder failure) is thrown; an existing file at path is left untouched.
void write_text_atomic(const std::string& path, const std::string& text);
// The same in pieces, for an output too large to hold whole: write() each piece, then
// commit() renames the file into place. Destroyed uncommitted (an exception on the way), it
// removes the temporary file, so nothing half-written appears at path.
class AtomicFileWriter {
public:
    explicit AtomicFileWriter(const std::string& path);  // InputError: cannot create
    ~AtomicFileWriter();
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
    void write(std::string_view bytes);  // InputError: cannot write (disk full?)
    void commit();                       // InputError: cannot flush or rename

private:
    std::string path_;
    std::string tmp_;
    std::FILE* file_ = nullptr;
};
void write_json_atomic(const std::string& path, const nlohmann::json& json);
// PNG of any depth OpenCV's encoder accepts (8- or 16-bit, 1/3/4 channels).
void write_png_atomic(const std::string& path, const cv::Mat& image);

// Disparity maps as 16-bit PNG data, KITTI convention: value = round(d * 256), 0 = no value.
// Input CV_32FC1 with kNoDisparity (or NaN, or negative) for "none". A true disparity that
// would round to 0 is stored as 1 (= 1/256 px) so it stays distinguishable from "none";
// values beyond 65535/256 px saturate at 65535.
cv::Mat encode_disparity_u16(const cv::Mat& disparity);
// Back to CV_32FC1 with kNoDisparity where the value is 0.
cv::Mat decode_disparity_u16(const cv::Mat& encoded);

// Reads a whole text file; InputError naming the file when it is missing or unreadable.
std::string read_text_file(const std::string& path);

// Creates a directory and its parents; InputError when that is impossible (e.g. a file is in
// the way).
void make_directories(const std::string& path);

}  // namespace dm642
