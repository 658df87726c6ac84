// The DM642 address map and event wiring of the board in one table each, so the Board, its
// debug dump, docs/models/board.md and the tests all read the same rows. Bases and sizes are
// restated here as literals and checked against each model's own constants at compile time:
// a model that moves a window breaks the build instead of silently leaving a hole.
#pragma once

#include <cstdint>

#include "models/cache/l2_controller.h"
#include "models/edma/edma.h"
#include "models/edma/param.h"
#include "models/emif/emif.h"
#include "models/intc/interrupt_selector.h"
#include "models/timer/timer.h"
#include "models/vport/video_port.h"

namespace dm642 {

enum class RegionId : uint8_t {
    kL2Sram,
    kEmifRegisters,
    kCacheRegisters,
    kTimer0,
    kTimer1,
    kInterruptSelector,
    kEdma,
    kTimer2,
    kVp0Registers,
    kVp1Registers,
    kVp2Registers,
    kQdma,
    kVp0Fifo,
    kVp1Fifo,
    kVp2Fifo,
    kSdramCe0,
};

// How the mapped size follows the configuration.
enum class RegionSize : uint8_t {
    kFixed,      // `size` as in the table
    kL2Sram,     // 256 KiB - l2.cache_kb (unmapped when 0: all of L2 is cache)
    kSdramSize,  // sdram.size_mb, at most `size` (the CE0 space)
};

struct AddressRegion {
    RegionId id;
    const char* name;  // bus mapping name
    uint64_t base;
    uint64_t size;  // the architectural window (kFixed) or its upper bound
    RegionSize sizing;
    const char* model;   // C++ target behind the window
    const char* source;  // where the base comes from
};

// Ascending by base. CE1..CE3 (flash, CPLD), McBSP, GPIO, I2C, PCI, EMAC and channel B of the
// video ports are not modelled and stay unmapped (TLM_ADDRESS_ERROR_RESPONSE).
inline constexpr AddressRegion kAddressMap[] = {
    {RegionId::kL2Sram, "l2.sram", 0x00000000, 0x40000, RegionSize::kL2Sram,
     "L2Controller (SRAM part)", "dm642-facts.md 2 (S6 CACHE_L2Mode)"},
    {RegionId::kEmifRegisters, "emif.regs", 0x01800000, 0x40000, RegionSize::kFixed,
     "EmifRegisters", "dm642-facts.md 3 (S6 csl_emifahal.h)"},
    {RegionId::kCacheRegisters, "cache.regs", 0x01840000, 0x8400, RegionSize::kFixed,
     "L2Registers (CCFG, MAR128..191)", "dm642-facts.md 2 (S6 csl_cachehal.h)"},
    {RegionId::kTimer0, "timer0", 0x01940000, 0x40000, RegionSize::kFixed, "Timer",
     "dm642-facts.md 6 (S6 csl_timerhal.h)"},
    {RegionId::kTimer1, "timer1", 0x01980000, 0x40000, RegionSize::kFixed, "Timer",
     "dm642-facts.md 6 (S6)"},
    {RegionId::kInterruptSelector, "intc", 0x019C0000, 0x40000, RegionSize::kFixed,
     "InterruptSelector (MUXH, MUXL, EXTPOL)", "S6 csl_irqhal.h _IRQ_MUXH_ADDR"},
    {RegionId::kEdma, "edma", 0x01A00000, 0x10000, RegionSize::kFixed,
     "Edma (PaRAM + channel registers)", "dm642-facts.md 4 (S6 csl_edmahal.h)"},
    {RegionId::kTimer2, "timer2", 0x01AC0000, 0x40000, RegionSize::kFixed, "Timer",
     "dm642-facts.md 6 (S6)"},
    {RegionId::kVp0Registers, "vp0.regs", 0x01C40000, 0x4000, RegionSize::kFixed, "VideoPort",
     "dm642-facts.md 5 (S6 csl_vphal.h)"},
    {RegionId::kVp1Registers, "vp1.regs", 0x01C44000, 0x4000, RegionSize::kFixed, "VideoPort",
     "dm642-facts.md 5 (S6)"},
    {RegionId::kVp2Registers, "vp2.regs", 0x01C48000, 0x4000, RegionSize::kFixed,
     "VideoPort (idle)", "dm642-facts.md 5 (S6)"},
    {RegionId::kQdma, "qdma", 0x02000000, 0x40, RegionSize::kFixed, "EdmaQdma",
     "dm642-facts.md 4 (S6 _EDMA_QOPT_ADDR)"},
    {RegionId::kVp0Fifo, "vp0.fifo", 0x74000000, 0x18, RegionSize::kFixed,
     "VideoPort::fifo_in (YSRCA, CBSRCA, CRSRCA)", "dm642-facts.md 5 (S6)"},
    {RegionId::kVp1Fifo, "vp1.fifo", 0x78000000, 0x18, RegionSize::kFixed, "VideoPort::fifo_in",
     "dm642-facts.md 5 (S6)"},
    {RegionId::kVp2Fifo, "vp2.fifo", 0x7C000000, 0x18, RegionSize::kFixed,
     "VideoPort::fifo_in (idle)", "dm642-facts.md 5 (S6)"},
    {RegionId::kSdramCe0, "sdram", 0x80000000, 0x10000000, RegionSize::kSdramSize,
     "Emif::data (SDRAM on CE0)", "dm642-facts.md 3 (S6 MAR128; CE1 at 0x90000000)"},
};
inline constexpr unsigned kAddressRegionCount = sizeof(kAddressMap) / sizeof(kAddressMap[0]);

constexpr const AddressRegion& address_region(RegionId id) {
    return kAddressMap[static_cast<unsigned>(id)];
}

namespace address_map_check {
constexpr bool ids_match_rows() {
    for (unsigned i = 0; i < kAddressRegionCount; ++i) {
        if (static_cast<unsigned>(kAddressMap[i].id) != i)
            return false;
    }
    return true;
}
constexpr bool ascending_and_disjoint() {
    for (unsigned i = 1; i < kAddressRegionCount; ++i) {
        if (kAddressMap[i - 1].base + kAddressMap[i - 1].size > kAddressMap[i].base)
            return false;
    }
    return true;
}
}  // namespace address_map_check
static_assert(address_map_check::ids_match_rows(), "RegionId must index kAddressMap");
static_assert(address_map_check::ascending_and_disjoint(), "address map windows overlap");

// The table must agree with the models' own constants.
static_assert(address_region(RegionId::kL2Sram).base == kL2Base);
static_assert(address_region(RegionId::kL2Sram).size == kL2TotalBytes);
static_assert(address_region(RegionId::kEmifRegisters).base == kEmifRegisterBase);
static_assert(address_region(RegionId::kEmifRegisters).size == kEmifRegisterWindow);
static_assert(address_region(RegionId::kCacheRegisters).base == kCacheRegisterBase);
static_assert(address_region(RegionId::kCacheRegisters).size == kCacheRegisterWindow);
static_assert(address_region(RegionId::kTimer0).base == Timer::kBase[0]);
static_assert(address_region(RegionId::kTimer1).base == Timer::kBase[1]);
static_assert(address_region(RegionId::kTimer2).base == Timer::kBase[2]);
static_assert(address_region(RegionId::kTimer0).size == Timer::kWindowBytes);
static_assert(address_region(RegionId::kInterruptSelector).base == InterruptSelector::kBase);
static_assert(address_region(RegionId::kInterruptSelector).size == InterruptSelector::kWindowBytes);
static_assert(address_region(RegionId::kEdma).base == kEdmaParamBase);
static_assert(address_region(RegionId::kEdma).size == edma_reg::kWindowBytes);
static_assert(address_region(RegionId::kQdma).base == kQdmaBase);
static_assert(address_region(RegionId::kQdma).size == edma_reg::kQdmaWindowBytes);
static_assert(address_region(RegionId::kVp0Registers).base == kVideoPortMap[0].reg_base);
static_assert(address_region(RegionId::kVp1Registers).base == kVideoPortMap[1].reg_base);
static_assert(address_region(RegionId::kVp2Registers).base == kVideoPortMap[2].reg_base);
static_assert(address_region(RegionId::kVp0Registers).size == vp::kRegisterWindowBytes);
static_assert(address_region(RegionId::kVp0Fifo).base == kVideoPortMap[0].fifo_base_a);
static_assert(address_region(RegionId::kVp1Fifo).base == kVideoPortMap[1].fifo_base_a);
static_assert(address_region(RegionId::kVp2Fifo).base == kVideoPortMap[2].fifo_base_a);
static_assert(address_region(RegionId::kVp0Fifo).size == vp::kFifoWindowBytes);
static_assert(address_region(RegionId::kSdramCe0).base == kSdramBase);

// --- Event wiring (EventLine sender -> receiver id) ---------------------------------------

// EDMA synchronisation events of the video ports: dm642-facts.md 5 (S6 csl_edma.h), the same
// numbers as kVideoPortMap; restated so the wiring table is complete in one place.
inline constexpr unsigned kVpEdmaEvent[3][3] = {{16, 17, 18}, {56, 57, 58}, {59, 60, 61}};
static_assert(kVpEdmaEvent[0][0] == kVideoPortMap[0].edma_event_y);
static_assert(kVpEdmaEvent[1][0] == kVideoPortMap[1].edma_event_y);
static_assert(kVpEdmaEvent[1][2] == kVideoPortMap[1].edma_event_cr);
static_assert(kVpEdmaEvent[2][0] == kVideoPortMap[2].edma_event_y);
// Timer EDMA events TINT0 1, TINT1 2, TINT2 19 (csl_edma.h EDMA_CHA_TINT*, C64x parts 6412
// and 6416; the DM642 block of that header was not reached: assumption).
inline constexpr unsigned kTimerEdmaEvent[3] = {1, 2, 19};
// System events at the interrupt selector (csl_irq.h, models/intc).
inline constexpr unsigned kTimerIrqEvent[3] = {irq_event::kTint0, irq_event::kTint1,
                                               irq_event::kTint2};
inline constexpr unsigned kVpIrqEvent[3] = {irq_event::kVint0, irq_event::kVint1,
                                            irq_event::kVint2};
inline constexpr unsigned kEdmaIrqEvent = irq_event::kEdmaInt;

}  // namespace dm642
