#include "kernels/image_check.h"

#include <array>
#include <cstdint>
#include <cstring>

namespace dm642 {

namespace {

uint32_t be32(const unsigned char* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
}

uint32_t crc32(const unsigned char* p, size_t n) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k)
                c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i)
        c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

std::string chunk_name(const unsigned char* p) {
    std::string name;
    for (int i = 0; i < 4; ++i)
        name += (p[i] >= 0x20 && p[i] < 0x7F) ? static_cast<char>(p[i]) : '?';
    return name;
}

std::string png_problem(const unsigned char* d, size_t size) {
    size_t pos = 8;
    bool first = true;
    for (;;) {
        if (size - pos < 12) {
            return "truncated PNG: the file ends at byte " + std::to_string(size) +
                   " before the IEND chunk";
        }
        const uint32_t length = be32(d + pos);
        const std::string name = chunk_name(d + pos + 4);
        if (first && name != "IHDR")
            return "corrupt PNG: the first chunk is " + name + ", expected IHDR";
        first = false;
        // PNG limits chunk lengths to 2^31 - 1 (PNG spec 5.3).
        if (length > 0x7FFFFFFFu)
            return "corrupt PNG: chunk " + name + " at byte " + std::to_string(pos) +
                   " has an invalid length";
        if (size - pos - 12 < length) {
            return "truncated PNG: chunk " + name + " at byte " + std::to_string(pos) + " needs " +
                   std::to_string(length) + " bytes, the file has " +
                   std::to_string(size - pos - 12) + " left";
        }
        const uint32_t stored = be32(d + pos + 8 + length);
        if (crc32(d + pos + 4, length + 4) != stored)
            return "corrupt PNG: CRC mismatch in chunk " + name + " at byte " + std::to_string(pos);
        if (name == "IEND")
            return "";
        pos += 12 + length;
    }
}

// Walks the marker segments up to the first start-of-scan, then requires an end-of-image
// marker after it: entropy-coded data stuffs every 0xFF with 0x00, so FF D9 cannot occur
// there by accident, and a file cut anywhere before its end has none.
std::string jpeg_problem(const unsigned char* d, size_t size) {
    size_t pos = 2;
    for (;;) {
        if (size - pos < 4)
            return "truncated JPEG: the file ends at byte " + std::to_string(size) +
                   " inside its headers";
        if (d[pos] != 0xFF)
            return "corrupt JPEG: expected a marker at byte " + std::to_string(pos);
        const unsigned char marker = d[pos + 1];
        if (marker == 0xFF) {  // fill byte before a marker
            ++pos;
            continue;
        }
        if (marker == 0xD9)
            return "corrupt JPEG: end of image before any scan data";
        const size_t length = (size_t(d[pos + 2]) << 8) | d[pos + 3];
        if (length < 2)
            return "corrupt JPEG: segment at byte " + std::to_string(pos) + " has length " +
                   std::to_string(length);
        if (size - pos - 2 < length)
            return "truncated JPEG: segment at byte " + std::to_string(pos) + " needs " +
                   std::to_string(length) + " bytes, the file has " +
                   std::to_string(size - pos - 2) + " left";
        pos += 2 + length;
        if (marker == 0xDA)
            break;
    }
    for (size_t i = pos; i + 1 < size; ++i) {
        if (d[i] == 0xFF && d[i + 1] == 0xD9)
            return "";
    }
    return "truncated JPEG: no end-of-image marker after the scan data (" + std::to_string(size) +
           " bytes)";
}

// Netpbm: P1..P6 header of whitespace-separated numbers with # comments; the binary kinds
// (P4 bitmap, P5 grey, P6 colour) must hold all the pixels the header announces.
std::string pnm_problem(const unsigned char* d, size_t size) {
    const char kind = static_cast<char>(d[1]);
    const int fields = (kind == '1' || kind == '4') ? 2 : 3;
    uint64_t value[3] = {0, 0, 0};
    size_t pos = 2;
    for (int f = 0; f < fields; ++f) {
        for (;;) {
            while (pos < size && std::strchr(" \t\r\n\v\f", d[pos]) != nullptr)
                ++pos;
            if (pos < size && d[pos] == '#') {
                while (pos < size && d[pos] != '\n')
                    ++pos;
                continue;
            }
            break;
        }
        if (pos >= size || d[pos] < '0' || d[pos] > '9')
            return std::string("corrupt P") + kind + " (Netpbm) header: expected " +
                   (f == 0   ? "the width"
                    : f == 1 ? "the height"
                             : "the maximum value");
        while (pos < size && d[pos] >= '0' && d[pos] <= '9' && value[f] < (uint64_t(1) << 40))
            value[f] = value[f] * 10 + static_cast<uint64_t>(d[pos++] - '0');
    }
    const uint64_t w = value[0];
    const uint64_t h = value[1];
    if (w == 0 || h == 0 || w > (1u << 20) || h > (1u << 20))
        return std::string("corrupt P") + kind + " (Netpbm) header: size " + std::to_string(w) +
               "x" + std::to_string(h);
    if (fields == 3 && (value[2] == 0 || value[2] > 65535))
        return std::string("corrupt P") + kind + " (Netpbm) header: maximum value " +
               std::to_string(value[2]) + ", expected 1..65535";
    if (kind != '4' && kind != '5' && kind != '6')
        return "";  // text formats: the decoder's own count check is quiet
    ++pos;          // the single whitespace byte after the header
    const uint64_t sample = fields == 3 && value[2] > 255 ? 2 : 1;
    const uint64_t need = kind == '4' ? (w + 7) / 8 * h : w * h * sample * (kind == '6' ? 3 : 1);
    const uint64_t have = pos <= size ? size - pos : 0;
    if (have < need) {
        return std::string("truncated P") + kind + " (Netpbm): " + std::to_string(w) + "x" +
               std::to_string(h) + " needs " + std::to_string(need) +
               " bytes of pixels, the file has " + std::to_string(have);
    }
    return "";
}

bool starts_with(const unsigned char* d, size_t size, const char* magic, size_t n) {
    return size >= n && std::memcmp(d, magic, n) == 0;
}

}  // namespace

std::string image_container_problem(const unsigned char* d, size_t size) {
    if (starts_with(d, size, "\x89PNG\r\n\x1a\n", 8))
        return png_problem(d, size);
    if (size >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF)
        return jpeg_problem(d, size);
    if (size >= 2 && d[0] == 'P' && d[1] >= '1' && d[1] <= '6')
        return pnm_problem(d, size);
    if (starts_with(d, size, "GIF8", 4))
        return "GIF is not a supported image format (PNG, JPEG, Netpbm, BMP or TIFF)";
    return "";
}

}  // namespace dm642
