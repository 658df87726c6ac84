#include "kernels/io.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "kernels/errors.h"
#include "kernels/image_check.h"
#include "kernels/pipeline.h"

namespace dm642 {

namespace fs = std::filesystem;

namespace {

std::string temp_path_for(const std::string& path) {
    return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void write_bytes_atomic(const std::string& path, const char* data, size_t size) {
    AtomicFileWriter writer(path);
    writer.write(std::string_view(data, size));
    writer.commit();
}

// The decoders report corrupt data on stderr (libpng's default error handler, libjpeg's
// warnings, OpenCV's log) where it would become a second, unattributed line; while one image
// decodes, fd 2 goes to a temporary file so its first line can join our one-line error.
// Images are decoded before any simulation thread runs, so nothing else is writing then.
class StderrCapture {
public:
    StderrCapture() {
        std::fflush(stderr);
        file_ = std::tmpfile();
        saved_ = file_ != nullptr ? ::dup(2) : -1;
        if (saved_ >= 0)
            ::dup2(::fileno(file_), 2);
    }
    ~StderrCapture() {
        restore();
        if (file_ != nullptr)
            std::fclose(file_);
    }
    StderrCapture(const StderrCapture&) = delete;
    StderrCapture& operator=(const StderrCapture&) = delete;

    std::string first_line() const {
        if (file_ == nullptr || saved_ < 0)
            return "";
        std::fflush(stderr);
        std::string text;
        std::rewind(file_);
        for (int c = std::fgetc(file_); c != EOF && text.size() < 200; c = std::fgetc(file_)) {
            if (c == '\n') {
                if (!text.empty())
                    break;
                continue;
            }
            text += static_cast<char>(c);
        }
        return text;
    }

private:
    void restore() {
        if (saved_ >= 0) {
            std::fflush(stderr);
            ::dup2(saved_, 2);
            ::close(saved_);
            saved_ = -1;
        }
    }
    std::FILE* file_ = nullptr;
    int saved_ = -1;
};

}  // namespace

namespace {

struct CachedImage {
    std::string path;
    int flags = 0;
    uintmax_t file_bytes = 0;
    fs::file_time_type modified;
    cv::Mat image;
};

struct ImageCache {
    bool enabled = false;
    size_t bytes = 0;
    std::vector<CachedImage> entries;
};

ImageCache& image_cache() {
    static ImageCache cache;
    return cache;
}

// The cached entry for (path, flags), or nullptr; drops an entry whose file changed.
const CachedImage* find_cached(ImageCache& cache, const std::string& path, int flags,
                               uintmax_t file_bytes, fs::file_time_type modified) {
    const auto hit = std::find_if(cache.entries.begin(), cache.entries.end(), [&](const auto& e) {
        return e.path == path && e.flags == flags;
    });
    if (hit == cache.entries.end())
        return nullptr;
    if (hit->file_bytes == file_bytes && hit->modified == modified)
        return &*hit;
    cache.bytes -= hit->image.total() * hit->image.elemSize();  // the file changed
    cache.entries.erase(hit);
    return nullptr;
}

// The file's size and modification time, the cache's key beside path and flags; false when
// the file system cannot say (then nothing is cached).
bool file_stamp(const std::string& path, uintmax_t& file_bytes, fs::file_time_type& modified) {
    std::error_code ec;
    file_bytes = fs::file_size(path, ec);
    if (ec)
        return false;
    modified = fs::last_write_time(path, ec);
    return !ec;
}

// Keeps `image` under (path, flags) while the cache has room; returns whether it did.
bool remember(ImageCache& cache, const std::string& path, int flags, uintmax_t file_bytes,
              fs::file_time_type modified, const cv::Mat& image) {
    const size_t bytes = image.total() * image.elemSize();
    if (image.empty() || cache.bytes + bytes > kImageCacheBytes)
        return false;
    cache.bytes += bytes;
    cache.entries.push_back({path, flags, file_bytes, modified, image});
    return true;
}

// What read_image, read_image_shared and load_grey_image share: the entry under (path, key)
// while the file's stamp still matches it, otherwise decode() (kept when the cache has room);
// `copy` says whether a caller gets its own clone of a kept image.
template <class Decode>
cv::Mat through_cache(const std::string& path, int key, bool copy, Decode decode) {
    ImageCache& cache = image_cache();
    uintmax_t file_bytes = 0;
    fs::file_time_type modified;
    if (!cache.enabled || !file_stamp(path, file_bytes, modified))
        return decode();
    if (const CachedImage* hit = find_cached(cache, path, key, file_bytes, modified))
        return copy ? hit->image.clone() : hit->image;
    cv::Mat image = decode();
    if (!remember(cache, path, key, file_bytes, modified, image))
        return image;
    return copy ? image.clone() : image;
}

cv::Mat cached_read(const std::string& path, int flags, bool copy) {
    return through_cache(path, flags, copy, [&] { return cv::imread(path, flags); });
}

// load_grey_image's entries: after every imread flag, so no read_image call can match them.
constexpr int kValidatedGrey = 1 << 30;

}  // namespace

void enable_image_cache() {
    image_cache().enabled = true;
}

cv::Mat read_image(const std::string& path, int flags) {
    return cached_read(path, flags, true);
}

cv::Mat read_image_shared(const std::string& path, int flags) {
    return cached_read(path, flags, false);
}

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), tmp_(temp_path_for(path)), file_(std::fopen(tmp_.c_str(), "wb")) {
    if (file_ == nullptr) {
        throw_input_error(path, "",
                          std::string("cannot create output file: ") + std::strerror(errno));
    }
}

AtomicFileWriter::~AtomicFileWriter() {
    if (file_ != nullptr) {
        std::fclose(file_);
        std::remove(tmp_.c_str());
    }
}

void AtomicFileWriter::write(std::string_view bytes) {
    if (file_ == nullptr)
        throw std::logic_error(path_ + ": write after commit");
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
        throw_input_error(path_, "", "cannot write output file (disk full?)");
}

void AtomicFileWriter::commit() {
    if (file_ == nullptr)
        throw std::logic_error(path_ + ": committed twice");
    const bool flushed = std::fflush(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) {
        std::remove(tmp_.c_str());
        throw_input_error(path_, "", "cannot write output file (disk full?)");
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
        const int err = errno;
        std::remove(tmp_.c_str());
        throw_input_error(path_, "",
                          std::string("cannot rename output into place: ") + std::strerror(err));
    }
}

namespace {

cv::Mat decode_grey_image(const std::string& path, const std::string& role) {
    std::error_code ec;
    if (path.empty())
        throw_input_error("", role, "no image file given");
    if (!fs::exists(path, ec))
        throw_input_error(path, role, "image file does not exist");
    if (!fs::is_regular_file(path, ec))
        throw_input_error(path, role, "not a regular file");
    if (fs::file_size(path, ec) == 0)
        throw_input_error(path, role, "image file is empty");
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
        throw_input_error(path, role, "image file cannot be opened for reading");
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(probe)),
                                           std::istreambuf_iterator<char>());
    probe.close();
    const std::string problem = image_container_problem(bytes.data(), bytes.size());
    if (!problem.empty())
        throw_input_error(path, role, problem);
    cv::Mat raw;
    std::string decoder_says;
    {
        const StderrCapture capture;
        try {
            raw = read_image(path, cv::IMREAD_UNCHANGED);
        } catch (const cv::Exception&) {
            raw = cv::Mat();
        }
        decoder_says = capture.first_line();
    }
    if (raw.empty()) {
        throw_input_error(path, role,
                          "cannot decode image (" +
                              (decoder_says.empty() ? std::string("not a PNG/JPEG/PGM/... file?")
                                                    : "decoder: " + decoder_says) +
                              ")");
    }
    if (raw.depth() != CV_8U && raw.depth() != CV_16U) {
        throw_input_error(path, role,
                          "unsupported pixel type (expected 8- or 16-bit grey or colour)");
    }
    const int channels = raw.channels();
    if (channels != 1 && channels != 3 && channels != 4) {
        throw_input_error(
            path, role,
            "unsupported channel count " + std::to_string(channels) + " (expected 1, 3 or 4)");
    }
    cv::Mat grey;
    if (channels == 3) {
        cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
    } else if (channels == 4) {
        cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
    } else {
        grey = raw;
    }
    if (grey.depth() == CV_16U) {
        cv::Mat eight;
        grey.convertTo(eight, CV_8U, 1.0 / 257.0);
        grey = eight;
    }
    if (grey.cols <= 0 || grey.rows <= 0)
        throw_input_error(path, role, "image has no pixels");
    return grey;
}

}  // namespace

cv::Mat load_grey_image(const std::string& path, const std::string& role) {
    // A path the file system cannot stamp (empty, missing, ...) is decoded, which says why.
    return through_cache(path, kValidatedGrey, true, [&] { return decode_grey_image(path, role); });
}

StereoPair load_stereo_pair(const std::string& left_path, const std::string& right_path) {
    StereoPair pair;
    pair.left = load_grey_image(left_path, "left");
    pair.right = load_grey_image(right_path, "right");
    if (pair.left.size() != pair.right.size()) {
        throw_input_error(right_path, "right",
                          "image size " + std::to_string(pair.right.cols) + "x" +
                              std::to_string(pair.right.rows) + " differs from the left image " +
                              left_path + " (" + std::to_string(pair.left.cols) + "x" +
                              std::to_string(pair.left.rows) + ")");
    }
    return pair;
}

void write_text_atomic(const std::string& path, const std::string& text) {
    write_bytes_atomic(path, text.data(), text.size());
}

void write_json_atomic(const std::string& path, const nlohmann::json& json) {
    write_text_atomic(path, json.dump(2) + "\n");
}

void write_png_atomic(const std::string& path, const cv::Mat& image) {
    std::vector<uchar> buffer;
    bool ok = false;
    try {
        ok = cv::imencode(".png", image, buffer);
    } catch (const cv::Exception& e) {
        throw std::runtime_error(path + ": PNG encoding failed: " + e.what());
    }
    if (!ok)
        throw std::runtime_error(path + ": PNG encoding failed");
    write_bytes_atomic(path, reinterpret_cast<const char*>(buffer.data()), buffer.size());
}

cv::Mat encode_disparity_u16(const cv::Mat& disparity) {
    if (disparity.type() != CV_32FC1) {
        throw std::invalid_argument("encode_disparity_u16: expected a CV_32FC1 map");
    }
    cv::Mat out(disparity.size(), CV_16UC1, cv::Scalar(0));
    for (int y = 0; y < disparity.rows; ++y) {
        const float* in = disparity.ptr<float>(y);
        uint16_t* o = out.ptr<uint16_t>(y);
        for (int x = 0; x < disparity.cols; ++x) {
            const float d = in[x];
            if (d == kNoDisparity || !std::isfinite(d) || d < 0)
                continue;
            const double scaled = std::round(static_cast<double>(d) * 256.0);
            o[x] = static_cast<uint16_t>(std::clamp(scaled, 1.0, 65535.0));
        }
    }
    return out;
}

cv::Mat decode_disparity_u16(const cv::Mat& encoded) {
    if (encoded.type() != CV_16UC1) {
        throw std::invalid_argument("decode_disparity_u16: expected a CV_16UC1 image");
    }
    cv::Mat out(encoded.size(), CV_32FC1);
    for (int y = 0; y < encoded.rows; ++y) {
        const uint16_t* in = encoded.ptr<uint16_t>(y);
        float* o = out.ptr<float>(y);
        for (int x = 0; x < encoded.cols; ++x) {
            o[x] = in[x] == 0 ? kNoDisparity : static_cast<float>(in[x] / 256.0);
        }
    }
    return out;
}

std::string read_text_file(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        throw_input_error(path, "", "file does not exist");
    if (!fs::is_regular_file(path, ec))
        throw_input_error(path, "", "not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw_input_error(path, "", "cannot be opened for reading");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void make_directories(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
        return;
    fs::create_directories(path, ec);
    if (ec || !fs::is_directory(path)) {
        throw_input_error(path, "", "cannot create output directory: " + ec.message());
    }
}

}  // namespace dm642
