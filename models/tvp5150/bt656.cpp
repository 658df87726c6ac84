#include "models/tvp5150/bt656.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <cstring>
#include <stdexcept>

namespace dm642::bt656 {

LineFlags line_flags(int line) {
    LineFlags flags{false, true};
    if (line < 1 || line > kLinesPerFrame)
        return flags;
    flags.f = line >= 313;
    const bool active1 = line >= kField1FirstLine && line <= 310;
    const bool active2 = line >= kField2FirstLine && line <= 623;
    flags.v = !(active1 || active2);
    return flags;
}

int active_row_of_line(int line) {
    if (line >= kField1FirstLine && line <= 310)
        return 2 * (line - kField1FirstLine);
    if (line >= kField2FirstLine && line <= 623)
        return 2 * (line - kField2FirstLine) + 1;
    return -1;
}

int line_of_active_row(int row) {
    if (row < 0 || row >= kActiveLines)
        return -1;
    return (row % 2 == 0) ? kField1FirstLine + row / 2 : kField2FirstLine + row / 2;
}

uint8_t encode_xy(bool f, bool v, bool h) {
    const unsigned F = f, V = v, H = h;
    const unsigned p3 = V ^ H, p2 = F ^ H, p1 = F ^ V, p0 = F ^ V ^ H;
    return static_cast<uint8_t>(0x80u | F << 6 | V << 5 | H << 4 | p3 << 3 | p2 << 2 | p1 << 1 |
                                p0);
}

namespace {

// The nearest code word by Hamming distance, searched over the eight words.
XyDecode search_xy(uint8_t xy) {
    XyDecode best;
    int best_distance = 9;
    for (unsigned fvh = 0; fvh < 8; ++fvh) {
        const bool f = fvh & 4, v = fvh & 2, h = fvh & 1;
        const uint8_t word = encode_xy(f, v, h);
        const int distance = static_cast<int>(std::bitset<8>(word ^ xy).count());
        if (distance < best_distance) {
            best_distance = distance;
            best.f = f;
            best.v = v;
            best.h = h;
            best.corrected = word;
        }
    }
    best.status = best_distance == 0   ? CodeStatus::kOk
                  : best_distance == 1 ? CodeStatus::kCorrected
                                       : CodeStatus::kUncorrectable;
    return best;
}

}  // namespace

XyDecode decode_xy(uint8_t xy) {
    // Every line carries two timing codes, so the search ran ~250 000 times per 25-frame run;
    // its answers for all 256 words fit in a table built once.
    static const std::array<XyDecode, 256> table = [] {
        std::array<XyDecode, 256> t{};
        for (unsigned w = 0; w < 256; ++w)
            t[w] = search_xy(static_cast<uint8_t>(w));
        return t;
    }();
    return table[xy];
}

Frame422 make_frame(uint8_t luma, uint8_t chroma) {
    Frame422 frame;
    const size_t n = static_cast<size_t>(frame.width) * frame.height;
    frame.y.assign(n, luma);
    frame.cb.assign(n / 2, chroma);
    frame.cr.assign(n / 2, chroma);
    return frame;
}

namespace {

void check_geometry(const Frame422& frame) {
    const size_t n = static_cast<size_t>(kActivePixels) * kActiveLines;
    if (frame.width != kActivePixels || frame.height != kActiveLines || frame.y.size() != n ||
        frame.cb.size() != n / 2 || frame.cr.size() != n / 2) {
        throw std::invalid_argument("bt656: frame must be 720x576 4:2:2");
    }
}

void put_code(uint8_t* out, uint8_t xy) {
    out[0] = 0xFF;
    out[1] = 0x00;
    out[2] = 0x00;
    out[3] = xy;
}

}  // namespace

void encode_line(const Frame422& frame, int line, uint8_t* out) {
    check_geometry(frame);
    if (line < 1 || line > kLinesPerFrame)
        throw std::invalid_argument("bt656: line 1..625");
    const LineFlags flags = line_flags(line);
    put_code(out + kEavOffset, encode_xy(flags.f, flags.v, true));
    for (size_t i = kEavOffset + 4; i < kSavOffset; i += 2) {
        out[i] = kBlankC;
        out[i + 1] = kBlankY;
    }
    put_code(out + kSavOffset, encode_xy(flags.f, flags.v, false));
    uint8_t* active = out + kActiveOffset;
    const int row = active_row_of_line(line);
    if (row < 0) {
        for (size_t i = 0; i < kActiveBytes; i += 2) {
            active[i] = kBlankC;
            active[i + 1] = kBlankY;
        }
        return;
    }
    const uint8_t* y = frame.y.data() + static_cast<size_t>(row) * kActivePixels;
    const uint8_t* cb = frame.cb.data() + static_cast<size_t>(row) * (kActivePixels / 2);
    const uint8_t* cr = frame.cr.data() + static_cast<size_t>(row) * (kActivePixels / 2);
    // Multiplexed order Cb0 Y0 Cr0 Y1 Cb1 Y2 Cr1 Y3 ... (BT.656 / UYVY).
    for (int i = 0; i < kActivePixels / 2; ++i) {
        active[4 * i + 0] = clamp_sample(cb[i]);
        active[4 * i + 1] = clamp_sample(y[2 * i]);
        active[4 * i + 2] = clamp_sample(cr[i]);
        active[4 * i + 3] = clamp_sample(y[2 * i + 1]);
    }
}

std::vector<uint8_t> encode_frame(const Frame422& frame) {
    std::vector<uint8_t> out(kLineBytes * kLinesPerFrame);
    for (int line = 1; line <= kLinesPerFrame; ++line) {
        encode_line(frame, line, out.data() + (line - 1) * kLineBytes);
    }
    return out;
}

std::vector<TimingCode> find_timing_codes(const uint8_t* data, size_t n) {
    std::vector<TimingCode> codes;
    codes.reserve(2);
    find_timing_codes(data, n, codes);
    return codes;
}

void find_timing_codes(const uint8_t* data, size_t n, std::vector<TimingCode>& codes) {
    codes.clear();
    if (data == nullptr || n < 4)
        return;
    // A well-formed line holds 0xFF only in its two preambles (samples are limited to 1..254),
    // so memchr skips the rest of the line word-wise instead of testing every byte.
    const size_t last = n - 4;  // the last position a whole preamble can start at
    size_t i = 0;
    while (i <= last) {
        const void* hit = std::memchr(data + i, 0xFF, last - i + 1);
        if (hit == nullptr)
            break;
        i = static_cast<size_t>(static_cast<const uint8_t*>(hit) - data);
        if (data[i + 1] == 0x00 && data[i + 2] == 0x00) {
            TimingCode code;
            code.position = i;
            code.xy = data[i + 3];
            code.decoded = decode_xy(code.xy);
            codes.push_back(code);
            i += 4;
        } else {
            ++i;
        }
    }
}

DecodedFrame decode_frame(const uint8_t* data, size_t n) {
    DecodedFrame result{make_frame(), {}};
    if (data == nullptr)
        n = 0;
    Frame422& frame = result.frame;
    DecodeReport& report = result.report;
    for (int line = 1; line <= kLinesPerFrame; ++line) {
        const size_t begin = static_cast<size_t>(line - 1) * kLineBytes;
        if (begin >= n) {
            report.truncated = true;
            break;
        }
        const size_t len = std::min(kLineBytes, n - begin);
        if (len < kLineBytes)
            report.truncated = true;
        ++report.lines;
        const uint8_t* bytes = data + begin;
        const std::vector<TimingCode> codes = find_timing_codes(bytes, len);
        const TimingCode* sav = nullptr;
        size_t sav_index = 0;
        for (size_t k = 0; k < codes.size(); ++k) {
            const CodeStatus status = codes[k].decoded.status;
            if (status == CodeStatus::kCorrected)
                ++report.corrected_codes;
            if (status == CodeStatus::kUncorrectable)
                ++report.uncorrectable_codes;
            if (sav == nullptr && status != CodeStatus::kUncorrectable && !codes[k].decoded.h) {
                sav = &codes[k];
                sav_index = k;
            }
        }
        const LineFlags expected = line_flags(line);
        if (sav == nullptr) {
            if (!expected.v)
                ++report.missing_sav;
            continue;
        }
        if (sav->decoded.f != expected.f || sav->decoded.v != expected.v) {
            ++report.flag_mismatches;
            continue;
        }
        const int row = active_row_of_line(line);
        if (row < 0)
            continue;
        const size_t start = sav->position + 4;
        size_t stop = len;
        if (sav_index + 1 < codes.size())
            stop = codes[sav_index + 1].position;
        const size_t avail = std::min(kActiveBytes, stop > start ? stop - start : 0);
        if (avail < kActiveBytes)
            ++report.short_lines;
        uint8_t* y = frame.y.data() + static_cast<size_t>(row) * kActivePixels;
        uint8_t* cb = frame.cb.data() + static_cast<size_t>(row) * (kActivePixels / 2);
        uint8_t* cr = frame.cr.data() + static_cast<size_t>(row) * (kActivePixels / 2);
        const uint8_t* a = bytes + start;
        for (size_t i = 0; i < avail; ++i) {
            const size_t pair = i / 4;
            switch (i % 4) {
                case 0:
                    cb[pair] = a[i];
                    break;
                case 1:
                    y[2 * pair] = a[i];
                    break;
                case 2:
                    cr[pair] = a[i];
                    break;
                default:
                    y[2 * pair + 1] = a[i];
                    break;
            }
        }
    }
    return result;
}

}  // namespace dm642::bt656
