// The C64x EDMA2 parameter RAM (PaRAM) entry and its OPT word, as TI's CSL header
// csl_edmahal.h (CHIP_DM642) lays them out: six 32-bit words per entry (OPT, SRC, CNT, DST,
// IDX, RLD), 0x1400 bytes at 0x01A00000 = 213 entries (64 channel entries, the null entry,
// one reserved entry, 147 link/reload entries). Plain C++ so the codec is unit-testable.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "models/core/register.h"

namespace dm642 {

constexpr uint32_t kEdmaChannels = 64;
constexpr uint32_t kEdmaParamBase = 0x01A00000u;  // csl_edmahal.h _EDMA_BASE_PRAM
constexpr uint32_t kEdmaParamBytes = 0x1400u;     // _EDMA_PRAM_SIZE (DM642)
constexpr uint32_t kEdmaEntryBytes = 24u;         // _EDMA_ENTRY_SIZE
constexpr uint32_t kEdmaEntries = kEdmaParamBytes / kEdmaEntryBytes;  // 213
constexpr uint32_t kEdmaNullEntry = kEdmaChannels;                    // _EDMA_NULL_PARAM
constexpr uint32_t kEdmaFirstLinkEntry = kEdmaChannels + 2;           // _EDMA_LINK_START
constexpr uint32_t kQdmaBase = 0x02000000u;                           // _EDMA_QOPT_ADDR

// OPT.PRI: on C64x 0 = urgent, 1 = high, 2 = medium, 3 = low; the queue index equals PRI.
enum class EdmaPriority : uint8_t { kUrgent = 0, kHigh = 1, kMedium = 2, kLow = 3 };
constexpr unsigned kEdmaQueues = 4;
// "urgent" | "high" | "medium" | "low" (the edma.vp_priority choices) -> 0..3; nullopt else.
std::optional<unsigned> edma_priority_from_name(const std::string& name);
const char* edma_priority_name(unsigned priority);

// OPT.SUM / OPT.DUM
enum class EdmaAddressMode : uint8_t { kFixed = 0, kIncrement = 1, kDecrement = 2, kIndex = 3 };
// OPT.ESIZE: 0 = 32-bit, 1 = 16-bit, 2 = 8-bit, 3 = reserved.
enum class EdmaElementSize : uint8_t { k32Bit = 0, k16Bit = 1, k8Bit = 2, kReserved = 3 };
// 4, 2, 1, or 0 for the reserved encoding.
uint32_t edma_element_bytes(EdmaElementSize size);

// Decoded OPT word. Bit positions (csl_edmahal.h masks): PRI 31:29, ESIZE 28:27, 2DS 26,
// SUM 25:24, 2DD 23, DUM 22:21, TCINT 20, TCC 19:16, TCCM 14:13, ATCINT 12, ATCC 10:5,
// PDTS 3, PDTD 2, LINK 1, FS 0. `tcc` here is the full 6-bit C64x completion code
// TCCM:TCC (the CSL example splits a code c as TCC = c & 0xF, TCCM = c >> 4).
struct EdmaOptions {
    unsigned priority = 0;  // raw 3-bit PRI field
    EdmaElementSize esize = EdmaElementSize::k32Bit;
    bool src_2d = false;
    EdmaAddressMode sum = EdmaAddressMode::kFixed;
    bool dst_2d = false;
    EdmaAddressMode dum = EdmaAddressMode::kFixed;
    bool tcint = false;
    unsigned tcc = 0;  // 0..63
    bool atcint = false;
    unsigned atcc = 0;  // 0..63
    bool pdts = false;
    bool pdtd = false;
    bool link = false;
    bool frame_sync = false;  // FS

    bool operator==(const EdmaOptions& o) const;
};

uint32_t encode_opt(const EdmaOptions& opt);
EdmaOptions decode_opt(uint32_t word);
// OPT.PRI alone (bits 31:29), for the queue choice made on every event.
constexpr unsigned opt_priority(uint32_t word) {
    return get_field(word, 29, 3);
}

// One PaRAM entry in its register form. CNT = FRMCNT(31:16) | ELECNT(15:0),
// IDX = FRMIDX(31:16) | ELEIDX(15:0) (both signed 16-bit), RLD = ELERLD(31:16) | LINK(15:0).
// FRMCNT holds "frames - 1" (the CSL example writes FRMCNT_OF(frameCount - 1)).
struct EdmaParam {
    uint32_t opt = 0;
    uint32_t src = 0;
    uint32_t cnt = 0;
    uint32_t dst = 0;
    uint32_t idx = 0;
    uint32_t rld = 0;

    uint32_t elecnt() const { return cnt & 0xFFFFu; }
    uint32_t frmcnt() const { return cnt >> 16; }
    int32_t eleidx() const { return static_cast<int16_t>(idx & 0xFFFFu); }
    int32_t frmidx() const { return static_cast<int16_t>(idx >> 16); }
    uint32_t elerld() const { return rld >> 16; }
    uint32_t link() const { return rld & 0xFFFFu; }
    EdmaOptions options() const { return decode_opt(opt); }

    void set_counts(uint32_t frmcnt, uint32_t elecnt) {
        cnt = ((frmcnt & 0xFFFFu) << 16) | (elecnt & 0xFFFFu);
    }
    void set_indexes(int32_t frmidx, int32_t eleidx) {
        idx = ((static_cast<uint32_t>(frmidx) & 0xFFFFu) << 16) |
              (static_cast<uint32_t>(eleidx) & 0xFFFFu);
    }
    void set_reload(uint32_t elerld, uint32_t link) {
        rld = ((elerld & 0xFFFFu) << 16) | (link & 0xFFFFu);
    }

    bool operator==(const EdmaParam& o) const;
};

// Byte offset of PaRAM entry `entry` from kEdmaParamBase, and the LINK field value that points
// at it (LINK holds the low 16 bits of the entry's address; the PaRAM starts at 0x01A00000).
constexpr uint32_t edma_entry_offset(uint32_t entry) {
    return entry * kEdmaEntryBytes;
}
constexpr uint32_t edma_link_to(uint32_t entry) {
    return edma_entry_offset(entry);
}
// The entry a LINK value addresses; nullopt when it is not the start of an entry in the PaRAM.
std::optional<uint32_t> edma_entry_of_link(uint32_t link);

}  // namespace dm642
