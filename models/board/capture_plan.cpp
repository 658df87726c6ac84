#include "models/board/capture_plan.h"

#include <stdexcept>
#include <string>

#include "models/board/address_map.h"
#include "models/core/params.h"
#include "models/tvp5150/bt656.h"

namespace dm642 {

namespace {

constexpr uint32_t kFifoRegister[3] = {vp::kYsrca, vp::kCbsrca, vp::kCrsrca};

uint32_t round_up(uint32_t v, uint32_t a) {
    return (v + a - 1) / a * a;
}

}  // namespace

CapturePlan plan_capture(const Config& config, const CaptureLayout& layout) {
    if (layout.ports == 0 || layout.ports > 3 || layout.buffers == 0 || layout.align == 0)
        throw std::invalid_argument("capture plan: ports 1..3 and at least one buffer needed");
    CapturePlan plan;
    plan.vp_setup = VideoPort::capture_setup(config);
    // The video port's FIFO thresholds and line packing (docs/models/vport.md): VCTHRLD1
    // doublewords for Y, half of it rounded up for Cb/Cr; lines padded to doublewords.
    const uint32_t thr_dw = plan.vp_setup.vcathrld & 0x3FFu;
    const bool scale = config.get_bool("vp.scale_half");
    const uint32_t y_line = round_up(scale ? 360 : 720, 8);
    const uint32_t c_line = round_up(scale ? 180 : 360, 8);
    const uint32_t block[3] = {thr_dw * 8, (thr_dw + 1) / 2 * 8, (thr_dw + 1) / 2 * 8};
    const uint32_t line[3] = {y_line, c_line, c_line};
    const unsigned priority = *edma_priority_from_name(config.get_string("edma.vp_priority"));

    uint32_t next_address = layout.sdram_address;
    unsigned next_entry = kEdmaFirstLinkEntry;
    for (unsigned p = 0; p < layout.ports; ++p) {
        for (unsigned c = 0; c < 3; ++c) {
            CaptureFifoPlan f;
            f.port = p;
            f.component = c;
            f.channel = kVpEdmaEvent[p][c];
            f.block_bytes = block[c];
            const uint32_t field = bt656::kFieldLines * line[c];
            if (f.block_bytes == 0 || field % f.block_bytes != 0 || f.block_bytes % 4 != 0) {
                throw std::invalid_argument("capture plan: a field of " + std::to_string(field) +
                                            " bytes is not a whole number of " +
                                            std::to_string(f.block_bytes) +
                                            "-byte threshold blocks (vp.threshold_bytes)");
            }
            f.events_per_field = field / f.block_bytes;
            f.field_bytes = field;
            f.first_link_entry = next_entry;
            next_entry += layout.buffers;
            if (next_entry > kEdmaEntries)
                throw std::invalid_argument("capture plan: the rings exceed the PaRAM");
            for (unsigned b = 0; b < layout.buffers; ++b) {
                f.buffers.push_back(next_address);
                next_address += round_up(field, layout.align);
            }
            EdmaOptions o;
            o.priority = priority;
            o.esize = EdmaElementSize::k32Bit;
            o.sum = EdmaAddressMode::kFixed;
            o.dst_2d = true;
            o.dum = EdmaAddressMode::kIncrement;
            o.frame_sync = false;  // array synchronised: one block per event
            o.tcint = true;
            o.tcc = f.channel;
            o.link = true;
            EdmaParam first;
            for (unsigned b = 0; b < layout.buffers; ++b) {
                EdmaParam e;
                e.opt = encode_opt(o);
                e.src = static_cast<uint32_t>(kVideoPortMap[p].fifo_base_a) + kFifoRegister[c];
                e.set_counts(f.events_per_field - 1, f.block_bytes / 4);
                e.dst = f.buffers[b];
                e.set_indexes(static_cast<int32_t>(f.block_bytes), 0);
                e.set_reload(0, edma_link_to(f.first_link_entry + (b + 1) % layout.buffers));
                plan.param_writes.emplace_back(f.first_link_entry + b, e);
                if (b == 0)
                    first = e;
            }
            plan.param_writes.emplace_back(f.channel, first);
            plan.channel_mask |= uint64_t{1} << f.channel;
            plan.fifos.push_back(std::move(f));
        }
    }
    return plan;
}

}  // namespace dm642
