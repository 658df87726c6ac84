#include "models/edma/param.h"

#include "models/core/register.h"

namespace dm642 {

std::optional<unsigned> edma_priority_from_name(const std::string& name) {
    if (name == "urgent")
        return 0u;
    if (name == "high")
        return 1u;
    if (name == "medium")
        return 2u;
    if (name == "low")
        return 3u;
    return std::nullopt;
}

const char* edma_priority_name(unsigned priority) {
    switch (priority) {
        case 0:
            return "urgent";
        case 1:
            return "high";
        case 2:
            return "medium";
        case 3:
            return "low";
        default:
            return "reserved";
    }
}

uint32_t edma_element_bytes(EdmaElementSize size) {
    switch (size) {
        case EdmaElementSize::k32Bit:
            return 4;
        case EdmaElementSize::k16Bit:
            return 2;
        case EdmaElementSize::k8Bit:
            return 1;
        case EdmaElementSize::kReserved:
            return 0;
    }
    return 0;
}

bool EdmaOptions::operator==(const EdmaOptions& o) const {
    return priority == o.priority && esize == o.esize && src_2d == o.src_2d && sum == o.sum &&
           dst_2d == o.dst_2d && dum == o.dum && tcint == o.tcint && tcc == o.tcc &&
           atcint == o.atcint && atcc == o.atcc && pdts == o.pdts && pdtd == o.pdtd &&
           link == o.link && frame_sync == o.frame_sync;
}

uint32_t encode_opt(const EdmaOptions& o) {
    uint32_t w = 0;
    w = set_field(w, 29, 3, o.priority);
    w = set_field(w, 27, 2, static_cast<uint32_t>(o.esize));
    w = set_field(w, 26, 1, o.src_2d);
    w = set_field(w, 24, 2, static_cast<uint32_t>(o.sum));
    w = set_field(w, 23, 1, o.dst_2d);
    w = set_field(w, 21, 2, static_cast<uint32_t>(o.dum));
    w = set_field(w, 20, 1, o.tcint);
    w = set_field(w, 16, 4, o.tcc & 0xFu);
    w = set_field(w, 13, 2, (o.tcc >> 4) & 0x3u);
    w = set_field(w, 12, 1, o.atcint);
    w = set_field(w, 5, 6, o.atcc);
    w = set_field(w, 3, 1, o.pdts);
    w = set_field(w, 2, 1, o.pdtd);
    w = set_field(w, 1, 1, o.link);
    w = set_field(w, 0, 1, o.frame_sync);
    return w;
}

EdmaOptions decode_opt(uint32_t w) {
    EdmaOptions o;
    o.priority = opt_priority(w);
    o.esize = static_cast<EdmaElementSize>(get_field(w, 27, 2));
    o.src_2d = get_field(w, 26, 1) != 0;
    o.sum = static_cast<EdmaAddressMode>(get_field(w, 24, 2));
    o.dst_2d = get_field(w, 23, 1) != 0;
    o.dum = static_cast<EdmaAddressMode>(get_field(w, 21, 2));
    o.tcint = get_field(w, 20, 1) != 0;
    o.tcc = get_field(w, 16, 4) | (get_field(w, 13, 2) << 4);
    o.atcint = get_field(w, 12, 1) != 0;
    o.atcc = get_field(w, 5, 6);
    o.pdts = get_field(w, 3, 1) != 0;
    o.pdtd = get_field(w, 2, 1) != 0;
    o.link = get_field(w, 1, 1) != 0;
    o.frame_sync = get_field(w, 0, 1) != 0;
    return o;
}

bool EdmaParam::operator==(const EdmaParam& o) const {
    return opt == o.opt && src == o.src && cnt == o.cnt && dst == o.dst && idx == o.idx &&
           rld == o.rld;
}

std::optional<uint32_t> edma_entry_of_link(uint32_t link) {
    if (link % kEdmaEntryBytes != 0 || link + kEdmaEntryBytes > kEdmaParamBytes) {
        return std::nullopt;
    }
    return link / kEdmaEntryBytes;
}

}  // namespace dm642
