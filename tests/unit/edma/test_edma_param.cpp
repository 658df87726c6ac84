// PaRAM entry / OPT codec against the bit layout of TI's csl_edmahal.h (CHIP_DM642).
#include <gtest/gtest.h>

#include "models/edma/param.h"

using namespace dm642;

TEST(EdmaParam, GeometryMatchesCslMacros) {
    EXPECT_EQ(kEdmaEntries, 213u);  // 0x1400 / 24
    EXPECT_EQ(kEdmaNullEntry, 64u);
    EXPECT_EQ(kEdmaFirstLinkEntry, 66u);
    EXPECT_EQ(kEdmaEntries - kEdmaFirstLinkEntry, 147u);  // _EDMA_LINK_CNT
}

TEST(EdmaParam, OptOfTheCslVideoCaptureExample) {
    // vportcap.c: PRI_MEDIUM, ESIZE_32BIT, 2DS_NO, SUM_NONE, 2DD_YES, DUM_INC, TCINT_YES,
    // TCC = tcc & 0xF, TCCM = tcc >> 4, LINK_YES, FS_NO; with tcc = 37.
    EdmaOptions o;
    o.priority = 2;
    o.dst_2d = true;
    o.dum = EdmaAddressMode::kIncrement;
    o.tcint = true;
    o.tcc = 37;
    o.link = true;
    // By hand from the CSL masks: 0x40000000 | 0x00800000 | 0x00200000 | 0x00100000 |
    // (5 << 16) | (2 << 13) | 0x2.
    EXPECT_EQ(encode_opt(o), 0x40B54002u);
    EXPECT_EQ(decode_opt(0x40B54002u), o);
}

TEST(EdmaParam, EachFieldDecodesFromItsCslMask) {
    EXPECT_EQ(decode_opt(0xE0000000u).priority, 7u);
    EXPECT_EQ(decode_opt(0x18000000u).esize, EdmaElementSize::kReserved);
    EXPECT_EQ(decode_opt(0x10000000u).esize, EdmaElementSize::k8Bit);
    EXPECT_TRUE(decode_opt(0x04000000u).src_2d);
    EXPECT_EQ(decode_opt(0x03000000u).sum, EdmaAddressMode::kIndex);
    EXPECT_EQ(decode_opt(0x02000000u).sum, EdmaAddressMode::kDecrement);
    EXPECT_TRUE(decode_opt(0x00800000u).dst_2d);
    EXPECT_EQ(decode_opt(0x00600000u).dum, EdmaAddressMode::kIndex);
    EXPECT_TRUE(decode_opt(0x00100000u).tcint);
    EXPECT_EQ(decode_opt(0x000F0000u).tcc, 15u);
    EXPECT_EQ(decode_opt(0x00006000u).tcc, 48u);  // TCCM supplies bits 5:4
    EXPECT_TRUE(decode_opt(0x00001000u).atcint);
    EXPECT_EQ(decode_opt(0x000007E0u).atcc, 63u);
    EXPECT_TRUE(decode_opt(0x00000008u).pdts);
    EXPECT_TRUE(decode_opt(0x00000004u).pdtd);
    EXPECT_TRUE(decode_opt(0x00000002u).link);
    EXPECT_TRUE(decode_opt(0x00000001u).frame_sync);
    // Bits 15 and 11 and 4 are not fields: a word with only them decodes to defaults.
    EXPECT_EQ(decode_opt(0x00008810u), EdmaOptions{});
}

TEST(EdmaParam, OptRoundTripsEveryFieldCombinationSample) {
    for (uint32_t seed = 1; seed < 2000; ++seed) {
        EdmaOptions o;
        uint32_t x = seed * 2654435761u;
        o.priority = x & 7;
        o.esize = static_cast<EdmaElementSize>((x >> 3) & 3);
        o.src_2d = (x >> 5) & 1;
        o.sum = static_cast<EdmaAddressMode>((x >> 6) & 3);
        o.dst_2d = (x >> 8) & 1;
        o.dum = static_cast<EdmaAddressMode>((x >> 9) & 3);
        o.tcint = (x >> 11) & 1;
        o.tcc = (x >> 12) & 63;
        o.atcint = (x >> 18) & 1;
        o.atcc = (x >> 19) & 63;
        o.pdts = (x >> 25) & 1;
        o.pdtd = (x >> 26) & 1;
        o.link = (x >> 27) & 1;
        o.frame_sync = (x >> 28) & 1;
        ASSERT_EQ(decode_opt(encode_opt(o)), o) << "seed " << seed;
    }
}

TEST(EdmaParam, CountsAndSignedIndexes) {
    EdmaParam p;
    p.set_counts(575, 180);
    EXPECT_EQ(p.cnt, (575u << 16) | 180u);
    EXPECT_EQ(p.frmcnt(), 575u);
    EXPECT_EQ(p.elecnt(), 180u);
    p.set_indexes(-720, -4);
    EXPECT_EQ(p.frmidx(), -720);
    EXPECT_EQ(p.eleidx(), -4);
    EXPECT_EQ(p.idx, 0xFD30FFFCu);
    p.set_reload(180, edma_link_to(70));
    EXPECT_EQ(p.elerld(), 180u);
    EXPECT_EQ(p.link(), 70u * 24u);
}

TEST(EdmaParam, LinkAddressesOnlyWholeEntriesInsideThePaRam) {
    EXPECT_EQ(edma_entry_of_link(0), 0u);
    EXPECT_EQ(edma_entry_of_link(66 * 24), 66u);
    EXPECT_EQ(edma_entry_of_link(212 * 24), 212u);
    EXPECT_FALSE(edma_entry_of_link(25).has_value());
    EXPECT_FALSE(edma_entry_of_link(213 * 24).has_value());
    EXPECT_FALSE(edma_entry_of_link(0xFFFF).has_value());
}

TEST(EdmaParam, PriorityNamesAndElementSizes) {
    EXPECT_EQ(edma_priority_from_name("urgent"), 0u);
    EXPECT_EQ(edma_priority_from_name("medium"), 2u);
    EXPECT_EQ(edma_priority_from_name("low"), 3u);
    EXPECT_FALSE(edma_priority_from_name("Medium").has_value());
    EXPECT_STREQ(edma_priority_name(1), "high");
    EXPECT_EQ(edma_element_bytes(EdmaElementSize::k32Bit), 4u);
    EXPECT_EQ(edma_element_bytes(EdmaElementSize::k16Bit), 2u);
    EXPECT_EQ(edma_element_bytes(EdmaElementSize::k8Bit), 1u);
    EXPECT_EQ(edma_element_bytes(EdmaElementSize::kReserved), 0u);
}
