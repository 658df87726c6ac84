// BT.656 codec: code words, protection bits, single-bit correction, uncorrectable errors,
// frame round trip and robustness against truncated or corrupt streams.
#include <gtest/gtest.h>

#include <bitset>
#include <random>

#include "models/tvp5150/bt656.h"

namespace bt = dm642::bt656;

namespace {

bt::Frame422 pattern_frame(uint32_t seed) {
    bt::Frame422 f = bt::make_frame();
    std::mt19937 rng(seed);
    for (auto& v : f.y)
        v = static_cast<uint8_t>(rng());
    for (auto& v : f.cb)
        v = static_cast<uint8_t>(rng());
    for (auto& v : f.cr)
        v = static_cast<uint8_t>(rng());
    return f;
}

}  // namespace

TEST(Bt656, CodeWordsMatchTheStandardTable) {
    // ITU-R BT.656 Table 2, in F V H order 000..111.
    const uint8_t expected[8] = {0x80, 0x9D, 0xAB, 0xB6, 0xC7, 0xDA, 0xEC, 0xF1};
    for (unsigned fvh = 0; fvh < 8; ++fvh) {
        EXPECT_EQ(bt::encode_xy(fvh & 4, fvh & 2, fvh & 1), expected[fvh]) << fvh;
    }
}

TEST(Bt656, ValidCodesDecodeCleanlyAndAreFourBitsApart) {
    for (unsigned a = 0; a < 8; ++a) {
        const uint8_t wa = bt::encode_xy(a & 4, a & 2, a & 1);
        const bt::XyDecode d = bt::decode_xy(wa);
        EXPECT_EQ(d.status, bt::CodeStatus::kOk);
        EXPECT_EQ(d.f, bool(a & 4));
        EXPECT_EQ(d.v, bool(a & 2));
        EXPECT_EQ(d.h, bool(a & 1));
        for (unsigned b = a + 1; b < 8; ++b) {
            const uint8_t wb = bt::encode_xy(b & 4, b & 2, b & 1);
            EXPECT_GE(std::bitset<8>(wa ^ wb).count(), 4u);
        }
    }
}

TEST(Bt656, EverySingleBitErrorIsCorrected) {
    for (unsigned fvh = 0; fvh < 8; ++fvh) {
        const uint8_t word = bt::encode_xy(fvh & 4, fvh & 2, fvh & 1);
        for (int bit = 0; bit < 8; ++bit) {
            const bt::XyDecode d = bt::decode_xy(static_cast<uint8_t>(word ^ (1u << bit)));
            EXPECT_EQ(d.status, bt::CodeStatus::kCorrected) << int(word) << " bit " << bit;
            EXPECT_EQ(d.corrected, word);
            EXPECT_EQ(d.h, bool(fvh & 1));
        }
    }
}

TEST(Bt656, EveryDoubleBitErrorIsUncorrectable) {
    for (unsigned fvh = 0; fvh < 8; ++fvh) {
        const uint8_t word = bt::encode_xy(fvh & 4, fvh & 2, fvh & 1);
        for (int b1 = 0; b1 < 8; ++b1) {
            for (int b2 = b1 + 1; b2 < 8; ++b2) {
                const uint8_t bad = static_cast<uint8_t>(word ^ (1u << b1) ^ (1u << b2));
                EXPECT_EQ(bt::decode_xy(bad).status, bt::CodeStatus::kUncorrectable)
                    << int(word) << " bits " << b1 << "," << b2;
            }
        }
    }
}

TEST(Bt656, LineStructureAndFieldTiming) {
    EXPECT_EQ(bt::kActiveOffset + bt::kActiveBytes, bt::kLineBytes);
    EXPECT_EQ(bt::line_flags(22).v, true);
    EXPECT_EQ(bt::line_flags(23).v, false);
    EXPECT_EQ(bt::line_flags(310).v, false);
    EXPECT_EQ(bt::line_flags(311).v, true);
    EXPECT_EQ(bt::line_flags(312).f, false);
    EXPECT_EQ(bt::line_flags(313).f, true);
    EXPECT_EQ(bt::line_flags(335).v, true);
    EXPECT_EQ(bt::line_flags(336).v, false);
    EXPECT_EQ(bt::line_flags(623).v, false);
    EXPECT_EQ(bt::line_flags(624).v, true);
    int active = 0;
    for (int line = 1; line <= bt::kLinesPerFrame; ++line)
        active += !bt::line_flags(line).v;
    EXPECT_EQ(active, 576);
    for (int row = 0; row < 576; ++row) {
        EXPECT_EQ(bt::active_row_of_line(bt::line_of_active_row(row)), row);
    }

    const bt::Frame422 f = pattern_frame(1);
    std::vector<uint8_t> line(bt::kLineBytes);
    bt::encode_line(f, 23, line.data());
    EXPECT_EQ(line[0], 0xFF);
    EXPECT_EQ(line[3], 0x9D);  // EAV, field 1, active
    EXPECT_EQ(line[bt::kSavOffset + 3], 0x80);
    EXPECT_EQ(line[4], bt::kBlankC);
    EXPECT_EQ(line[5], bt::kBlankY);
    EXPECT_EQ(line[bt::kActiveOffset + 1], bt::clamp_sample(f.y[0]));
    bt::encode_line(f, 1, line.data());
    EXPECT_EQ(line[3], 0xB6);  // EAV, field 1, blanking
    bt::encode_line(f, 400, line.data());
    EXPECT_EQ(line[bt::kSavOffset + 3], 0xC7);  // SAV, field 2, active
}

TEST(Bt656, FrameRoundTripIsExactAfterReservedCodeClamping) {
    const bt::Frame422 f = pattern_frame(7);
    const std::vector<uint8_t> stream = bt::encode_frame(f);
    ASSERT_EQ(stream.size(), bt::kLineBytes * 625);
    const bt::DecodedFrame d = bt::decode_frame(stream.data(), stream.size());
    EXPECT_TRUE(d.report.ok());
    EXPECT_EQ(d.report.lines, 625u);
    for (size_t i = 0; i < f.y.size(); ++i)
        ASSERT_EQ(d.frame.y[i], bt::clamp_sample(f.y[i])) << i;
    for (size_t i = 0; i < f.cb.size(); ++i) {
        ASSERT_EQ(d.frame.cb[i], bt::clamp_sample(f.cb[i]));
        ASSERT_EQ(d.frame.cr[i], bt::clamp_sample(f.cr[i]));
    }
    // The stream carries no stray preambles: exactly EAV + SAV per line.
    EXPECT_EQ(bt::find_timing_codes(stream.data(), stream.size()).size(), 2u * 625u);
}

TEST(Bt656, SingleBitErrorInASavIsCorrectedAndTheLineStillDecodes) {
    const bt::Frame422 f = pattern_frame(3);
    std::vector<uint8_t> stream = bt::encode_frame(f);
    const size_t line100 = 99 * bt::kLineBytes;
    stream[line100 + bt::kSavOffset + 3] ^= 0x04;
    const bt::DecodedFrame d = bt::decode_frame(stream.data(), stream.size());
    EXPECT_EQ(d.report.corrected_codes, 1u);
    EXPECT_EQ(d.report.uncorrectable_codes, 0u);
    EXPECT_TRUE(d.report.ok());
    const int row = bt::active_row_of_line(100);
    EXPECT_EQ(d.frame.y[row * 720 + 5], bt::clamp_sample(f.y[row * 720 + 5]));
}

TEST(Bt656, UncorrectableSavIsReportedAndTheLineIsNotDecoded) {
    bt::Frame422 f = bt::make_frame(200, 128);
    std::vector<uint8_t> stream = bt::encode_frame(f);
    const size_t line100 = 99 * bt::kLineBytes;
    stream[line100 + bt::kSavOffset + 3] ^= 0x03;
    const bt::DecodedFrame d = bt::decode_frame(stream.data(), stream.size());
    EXPECT_EQ(d.report.uncorrectable_codes, 1u);
    EXPECT_EQ(d.report.missing_sav, 1u);
    EXPECT_FALSE(d.report.ok());
    const int row = bt::active_row_of_line(100);
    EXPECT_EQ(d.frame.y[row * 720], bt::kBlankY);
    EXPECT_EQ(d.frame.y[(row + 2) * 720], 200);
}

TEST(Bt656, TruncatedStreamsAreFlaggedWithoutReadingPastTheSpan) {
    const bt::Frame422 f = pattern_frame(5);
    const std::vector<uint8_t> stream = bt::encode_frame(f);
    for (size_t n : {size_t{0}, size_t{1}, size_t{3}, size_t{287}, size_t{290},
                     bt::kLineBytes * 30 + 1000, stream.size() - 1}) {
        // A heap copy of exactly n bytes, so a read past the span would hit the sanitizer.
        std::vector<uint8_t> part(stream.begin(), stream.begin() + static_cast<long>(n));
        const bt::DecodedFrame d = bt::decode_frame(part.data(), part.size());
        EXPECT_TRUE(d.report.truncated) << n;
        EXPECT_FALSE(d.report.ok()) << n;
    }
    const bt::DecodedFrame cut = bt::decode_frame(stream.data(), bt::kLineBytes * 30 + 1000);
    EXPECT_EQ(cut.report.short_lines, 1u);
    EXPECT_EQ(bt::decode_frame(nullptr, 100).report.lines, 0u);
}

TEST(Bt656, RandomGarbageNeverCrashesTheDecoder) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<uint8_t> junk(1 + rng() % (3 * bt::kLineBytes));
        for (auto& b : junk)
            b = static_cast<uint8_t>(rng() % 4 == 0 ? 0xFF : rng() % 3 == 0 ? 0 : rng());
        const bt::DecodedFrame d = bt::decode_frame(junk.data(), junk.size());
        EXPECT_TRUE(d.report.truncated);
    }
}

TEST(Bt656, EncoderRejectsWrongGeometry) {
    bt::Frame422 f = bt::make_frame();
    f.y.pop_back();
    std::vector<uint8_t> line(bt::kLineBytes);
    EXPECT_THROW(bt::encode_line(f, 23, line.data()), std::invalid_argument);
    EXPECT_THROW(bt::encode_line(bt::make_frame(), 0, line.data()), std::invalid_argument);
}
