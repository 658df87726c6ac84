// Checks an image file's container before a decoder sees it. The decoders behind cv::imread
// (libpng, libjpeg, OpenCV's PNM reader) print their own complaints to stderr and then fail
// with no reason; checking the structure first turns the common cases (truncated files, bad
// CRCs, unsupported formats) into one line that says what is wrong and where.
#pragma once

#include <cstddef>
#include <string>

namespace dm642 {

// An empty string when nothing is wrong with the container (or the format is one we do not
// inspect), otherwise what is wrong, e.g. "truncated PNG: chunk IDAT at byte 33 needs 65536
// bytes, the file has 267 left". Never reads outside [data, data + size).
std::string image_container_problem(const unsigned char* data, size_t size);

}  // namespace dm642
