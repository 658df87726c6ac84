// Which bus master issued a transaction. The EMIF arbitrates and keeps statistics per master,
// so every initiator attaches this extension (an unmarked transaction counts as "cpu").
#pragma once

#include <tlm>

#include <cstdint>

namespace dm642 {

enum class MasterKind : uint8_t { kCpu = 0, kEdma = 1, kL2Cache = 2, kTraffic = 3, kQdma = 4 };

const char* master_kind_name(MasterKind kind);

struct MasterIdExtension : tlm::tlm_extension<MasterIdExtension> {
    MasterKind kind = MasterKind::kCpu;
    // EDMA: priority queue 0 = urgent .. 3 = low; others 0.
    uint8_t priority = 0;
    // EDMA channel or traffic stream number, for per-channel statistics.
    uint16_t channel = 0;

    tlm::tlm_extension_base* clone() const override { return new MasterIdExtension(*this); }
    void copy_from(const tlm::tlm_extension_base& other) override {
        *this = static_cast<const MasterIdExtension&>(other);
    }
};

inline MasterKind master_of(const tlm::tlm_generic_payload& tx) {
    const MasterIdExtension* ext = nullptr;
    tx.get_extension(ext);
    return ext ? ext->kind : MasterKind::kCpu;
}

inline const char* master_kind_name(MasterKind kind) {
    switch (kind) {
        case MasterKind::kCpu:
            return "cpu";
        case MasterKind::kEdma:
            return "edma";
        case MasterKind::kL2Cache:
            return "l2";
        case MasterKind::kTraffic:
            return "traffic";
        case MasterKind::kQdma:
            return "qdma";
    }
    return "unknown";
}

}  // namespace dm642
