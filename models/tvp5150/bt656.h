// ITU-R BT.656 (625/50) codec: plain C++ with no SystemC, so it can be unit-tested and fuzzed
// on its own. The TVP5150 model encodes frames with it and the video port parses lines with
// it. Every decoder entry point takes a byte span and never reads past it: a truncated or
// corrupt stream yields flags and counters, never a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dm642::bt656 {

// 625/50 line structure (dm642-facts.md 8, S12 p.155): 864 sample periods = 1728 bytes per
// line; the line begins with EAV, then horizontal blanking, then SAV and 1440 active bytes.
constexpr size_t kLineBytes = 1728;
constexpr int kLinesPerFrame = 625;
constexpr int kActivePixels = 720;
constexpr int kActiveLines = 576;
constexpr int kFieldLines = 288;
constexpr size_t kActiveBytes = 1440;
constexpr size_t kEavOffset = 0;
constexpr size_t kSavOffset = 284;
constexpr size_t kActiveOffset = 288;
constexpr uint8_t kBlankY = 0x10;
constexpr uint8_t kBlankC = 0x80;
// Field 1 active lines 23-310, field 2 336-623 (dm642-facts.md 8, S12 Table 4-2).
constexpr int kField1FirstLine = 23;
constexpr int kField2FirstLine = 336;

struct LineFlags {
    bool f;  // 0 = field 1, 1 = field 2
    bool v;  // 1 = vertical blanking
};

// Flags of frame line 1..625 (BT.656 625-line table). Out-of-range lines give blanking.
LineFlags line_flags(int line);
// Frame row 0..575 of an active line, -1 for a blanking line. Field 1 carries the even
// rows (line 23 = row 0), field 2 the odd rows (line 336 = row 1).
int active_row_of_line(int line);
int line_of_active_row(int row);

// Timing reference byte XY = 1 F V H P3 P2 P1 P0 with P3 = V^H, P2 = F^H, P1 = F^V,
// P0 = F^V^H (ITU-R BT.656 Table 2).
uint8_t encode_xy(bool f, bool v, bool h);

enum class CodeStatus : uint8_t { kOk, kCorrected, kUncorrectable };

struct XyDecode {
    bool f = false;
    bool v = false;
    bool h = false;
    CodeStatus status = CodeStatus::kUncorrectable;
    uint8_t corrected = 0;  // the valid code word the received byte was decoded to
};

// DEDSEC-style check: the eight valid code words are 4 bits apart, so a received byte one
// bit away from a valid word is corrected and two or more bits away is uncorrectable (the
// video port then sets VPIS.SERRx, dm642-facts.md 5, S12 p.67). Bit 7 counts like the rest.
XyDecode decode_xy(uint8_t xy);

// One 4:2:2 picture: Y width x height, Cb and Cr (width / 2) x height, row-major.
struct Frame422 {
    int width = kActivePixels;
    int height = kActiveLines;
    std::vector<uint8_t> y;
    std::vector<uint8_t> cb;
    std::vector<uint8_t> cr;
};

// A 720x576 frame filled with Y = luma, Cb = Cr = chroma.
Frame422 make_frame(uint8_t luma = kBlankY, uint8_t chroma = kBlankC);

// 0x00 and 0xFF are reserved for timing references in 8-bit BT.656, so the encoder
// limits every sample to 1..254 (picture values 0 and 255 become 1 and 254).
constexpr uint8_t clamp_sample(uint8_t v) {
    return v == 0 ? 1 : (v == 255 ? 254 : v);
}

// Writes frame line `line` (1..625) as kLineBytes bytes into out. The frame must be
// 720x576 (std::invalid_argument otherwise).
void encode_line(const Frame422& frame, int line, uint8_t* out);
std::vector<uint8_t> encode_frame(const Frame422& frame);

struct TimingCode {
    size_t position = 0;  // offset of the FF byte in the scanned span
    uint8_t xy = 0;
    XyDecode decoded;
};

// Every FF 00 00 XY preamble inside [data, data + n); a preamble cut off by the end of the
// span is not reported.
std::vector<TimingCode> find_timing_codes(const uint8_t* data, size_t n);
// The same into `codes` (cleared first): a caller that searches every line keeps one vector
// and so allocates nothing per line.
void find_timing_codes(const uint8_t* data, size_t n, std::vector<TimingCode>& codes);

struct DecodeReport {
    size_t lines = 0;                // lines (whole or partial) present in the stream
    size_t corrected_codes = 0;      // single-bit errors corrected
    size_t uncorrectable_codes = 0;  // -> SERR in the video port
    size_t missing_sav = 0;          // lines without a usable SAV (not decoded)
    size_t flag_mismatches = 0;      // F/V of a SAV disagreeing with the line's position
    size_t short_lines = 0;          // active data cut short (truncation or early EAV)
    bool truncated = false;          // fewer than 625 whole lines
    bool ok() const {
        return uncorrectable_codes == 0 && missing_sav == 0 && flag_mismatches == 0 &&
               short_lines == 0 && !truncated;
    }
};

struct DecodedFrame {
    Frame422 frame;  // undecodable parts stay black
    DecodeReport report;
};

// Decodes a stream that starts at line 1; line k occupies bytes [(k-1)*1728, k*1728).
DecodedFrame decode_frame(const uint8_t* data, size_t n);

}  // namespace dm642::bt656
