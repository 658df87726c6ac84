// TI IMGLIB reference kernels as loop nests; docs/models/c64x.md "Reference kernels" derives
// each body from the header text quoted in the comments.
#include "models/c64x/imglib_reference.h"

#include <cstdlib>
#include <functional>
#include <stdexcept>

namespace dm642 {

namespace {

const char* const kImglib2 = "IMGLIB-2 v2.0.1 header (dm642-facts.md S10)";
const char* const kImglib1 = "IMGLIB 1.03 C64x header (dm642-facts.md S11)";

void require(bool ok, const char* what) {
    if (!ok)
        throw std::invalid_argument(what);
}

}  // namespace

// S9 (TI's scheduled IMG_sad_16x16.s): a 3-cycle loop per 16-pixel row with 2 LDNDW (source,
// unaligned) + 2 LDDW (reference), 4 SUBABS4, 4 DOTPU4 (weights 0x01010101 sum the four
// absolute differences), BDEC. Two accumulators take two products each (4 ADD per row), joined
// after the loop.
KernelDesc img_sad_16x16() {
    KernelDesc k;
    k.name = "IMG_sad_16x16";
    LoopDesc rows;
    rows.name = "rows";
    rows.trips = 16;
    rows.body = {{"LDNDW", 2}, {"LDDW", 2}, {"SUBABS4", 4}, {"DOTPU4", 4}, {"ADD", 4}, {"BDEC", 1}};
    rows.path = {"LDNDW", "SUBABS4", "DOTPU4", "ADD", "ADD"};
    rows.recurrence_latency = 1;  // accumulator ADD
    rows.why = "S9: 3-cycle loop per row, 2xLDNDW + 2xLDDW, 4xSUBABS4, 4xDOTPU4, BDEC";
    k.loops.push_back(rows);
    k.finish_path = {"ADD"};  // join the two accumulators into the return value
    return k;
}

// Header: "The inner loops that perform the 8x8 mads are completely unrolled and the outer two
// loops are collapsed together. In addition all source image data is pre-loaded into
// registers." "The inner loop comprises 64 instructions that are executed in 8 cycles."
// "the loop iteration that it was encountered on is stored. A short divide loop after the
// search loop converts this value into X and Y coordinates."
KernelDesc img_mad_8x8(int sx, int sy) {
    require(sx > 0 && sy > 0, "IMG_mad_8x8: sx, sy > 0");
    KernelDesc k;
    k.name = "IMG_mad_8x8";
    k.setup_ops = {{"LDDW", 8}};  // the 8x8 source block into 16 registers
    k.setup_path = {"LDDW"};
    LoopDesc pos;
    pos.name = "positions";
    pos.trips = int64_t{sx} * sy;
    // 8 rows of 8 reference pixels (non-aligned), 16 SUBABS4 + 16 DOTPU4, a 15-ADD tree, the
    // running minimum (SUB, SHRU of the sign, 2 conditional MV), the collapsed x/y pointer walk
    // (pointer ADD, row counter SUB, conditional wrap ADD and counter reload MV), BDEC: 64 ops.
    pos.body = {{"LDNDW", 8}, {"SUBABS4", 16}, {"DOTPU4", 16}, {"ADD", 15}, {"SUB", 1}, {"SHRU", 1},
                {"MV", 2},    {"ADD", 2},      {"SUB", 1},     {"MV", 1},   {"BDEC", 1}};
    pos.path = {"LDNDW", "SUBABS4", "DOTPU4", "ADD", "ADD", "ADD", "ADD", "SUB", "SHRU", "MV"};
    pos.recurrence_latency = 3;  // minimum: SUB -> SHRU -> conditional MV of the best value
    pos.why = "header: 64 instructions in 8 cycles, 8x8 fully unrolled, x/y loops collapsed";
    k.loops.push_back(pos);
    // The iteration index is < 2^16 (x and y are returned as 16-bit halves), so a 16-step SUBC
    // divide leaves the quotient in the low and the remainder in the high half.
    LoopDesc div;
    div.name = "divide";
    div.trips = 16;
    div.body = {{"SUBC", 1}, {"BDEC", 1}};
    div.path = {"SUBC"};
    div.recurrence_latency = 1;
    div.why = "header: 'a short divide loop after the search loop'; 16 SUBC steps (assumption)";
    k.loops.push_back(div);
    k.finish_path = {"PACK2", "STW"};  // pack x, y and store match[0] (match[1] in parallel)
    return k;
}

// Header: "The two outer loops are merged, the two inner loops are merged. The inner loop
// process 2 lines of 2 search locations in parallel." v must be even.
KernelDesc img_mad_16x16(int h, int v) {
    require(h > 0 && v > 0 && v % 2 == 0, "IMG_mad_16x16: h > 0, v even > 0");
    KernelDesc k;
    k.name = "IMG_mad_16x16";
    LoopDesc lines;
    lines.name = "line_pairs";
    lines.trips = 8;  // 16 lines, 2 per iteration
    // 2 source lines (4 LDNDW), 2 new reference lines (4 LDNDW; the third line of the pair of
    // locations is the first of the next iteration), 2 locations x 2 lines x 4 words of
    // SUBABS4 + DOTPU4, 16 ADD into one accumulator per location, BDEC.
    lines.body = {{"LDNDW", 8}, {"SUBABS4", 16}, {"DOTPU4", 16}, {"ADD", 16}, {"BDEC", 1}};
    lines.path = {"LDNDW", "SUBABS4", "DOTPU4", "ADD", "ADD", "ADD", "ADD"};
    lines.recurrence_latency = 1;
    lines.outer_trips = int64_t{h} * v / 2;  // merged x/y loop over pairs of locations
    // per pair: 2 x running minimum (SUB, SHRU, 2 MV), pointer walk (ADD, SUB, ADD, MV),
    // clearing the two accumulators (2 MVK)
    lines.outer_ops = {{"SUB", 2}, {"SHRU", 2}, {"MV", 4}, {"ADD", 2},
                       {"SUB", 1}, {"MV", 1},   {"MVK", 2}};
    lines.why = "header: inner loop does 2 lines of 2 locations; outer loops merged";
    k.loops.push_back(lines);
    k.finish_path = {"PACK2", "STW"};
    return k;
}

// IMGLIB 1.03 img_pix_expand: 8-bit to 16-bit. Per 16 pixels: 2 LDDW, 4 UNPKHU4 + 4 UNPKLU4,
// 4 STDW, BDEC (the .D unit bound gives the header's 3 cycles per 16 pixels).
KernelDesc img_pix_expand(int n) {
    require(n > 0 && n % 16 == 0, "IMG_pix_expand: n a positive multiple of 16");
    KernelDesc k;
    k.name = "IMG_pix_expand";
    k.setup_path = {"SHRU"};  // trip count n / 16
    LoopDesc loop;
    loop.name = "pixels16";
    loop.trips = n / 16;
    loop.body = {{"LDDW", 2}, {"UNPKHU4", 4}, {"UNPKLU4", 4}, {"STDW", 4}, {"BDEC", 1}};
    loop.path = {"LDDW", "UNPKLU4", "STDW"};
    loop.why = "16 pixels per iteration: 16 B in, 32 B out, all on .D";
    k.loops.push_back(loop);
    return k;
}

// IMGLIB 1.03 img_pix_sat: 16-bit to saturated 8-bit. Per 16 pixels: 4 LDDW, 4 SPACKU4,
// 2 STDW, BDEC. The header's constant "includes 6 cycles of function call overhead".
KernelDesc img_pix_sat(int n) {
    require(n > 0 && n % 16 == 0, "IMG_pix_sat: n a positive multiple of 16");
    KernelDesc k;
    k.name = "IMG_pix_sat";
    k.setup_path = {"SHRU"};
    LoopDesc loop;
    loop.name = "pixels16";
    loop.trips = n / 16;
    loop.body = {{"LDDW", 4}, {"SPACKU4", 4}, {"STDW", 2}, {"BDEC", 1}};
    loop.path = {"LDDW", "SPACKU4", "STDW"};
    loop.why = "16 pixels per iteration: 32 B in, 16 B out, all on .D";
    k.loops.push_back(loop);
    return k;
}

// IMGLIB-2 IMG_sobel_3x3_16 (16-bit unsigned in/out): "Four output pixels are computed per
// iteration"; all (rows - 2) lines are processed as one run of pixels ("makes the control much
// simpler"). 16-bit sums of 16-bit inputs overflow, so the arithmetic is per pixel in 32 bits:
// each mask is (p + q) + 2r on one side minus the same on the other: ADD + ADDAH (x + 2y on .D)
// twice and a SUB; then ABS, ABS, ADD, saturation to 0xFFFF (CMPGTU + conditional MV).
KernelDesc img_sobel_3x3_16(int cols, int rows) {
    require(cols >= 4 && cols % 2 == 0 && rows >= 3, "IMG_sobel_3x3_16: cols even >= 4, rows >= 3");
    KernelDesc k;
    k.name = "IMG_sobel_3x3_16";
    k.setup_path = {"SUB", "MPY", "SHRU"};  // trip count cols * (rows - 2) / 4
    LoopDesc loop;
    loop.name = "pixels4";
    loop.trips = int64_t{cols} * (rows - 2) / 4;
    // 3 rows x 6 halfwords: 6 LDNDW, unpacked by 9 EXTU + 9 SHRU; per output H and V:
    // 4 ADD + 4 ADDAH + 2 SUB; 2 ABS, ADD, CMPGTU, MV; 2 PACK2 + STDW for 4 outputs; BDEC.
    loop.body = {{"LDNDW", 6}, {"EXTU", 9}, {"SHRU", 9}, {"ADD", 16},   {"ADDAH", 16},
                 {"SUB", 8},   {"ABS", 8},  {"ADD", 4},  {"CMPGTU", 4}, {"MV", 4},
                 {"PACK2", 2}, {"STDW", 1}, {"BDEC", 1}};
    loop.path = {"LDNDW", "EXTU",   "ADD", "ADDAH", "SUB", "ABS",
                 "ADD",   "CMPGTU", "MV",  "PACK2", "STDW"};
    loop.why = "header: 4 outputs per iteration; per-pixel 32-bit Sobel with ADDAH for 2x";
    k.loops.push_back(loop);
    return k;
}

// IMGLIB-2 IMG_corr_3x3_i16_c16s: "The inner loops are unrolled completely, and the outer loop
// is unrolled 4 times. Half-word unsigned multiplication is used here. Non-aligned loads and
// stores are used." Per 4 outputs: 3 rows x 6 halfwords (6 LDNDW), 36 MPYU, 32 ADD, 4 STNDW
// of the 4 long (40-bit in 64) results.
KernelDesc img_corr_3x3_i16_c16s(int n_out) {
    require(n_out > 0 && n_out % 4 == 0, "IMG_corr_3x3_i16_c16s: n_out a multiple of 4");
    KernelDesc k;
    k.name = "IMG_corr_3x3_i16_c16s";
    k.setup_ops = {{"LDNDW", 3}};  // the 9 mask halfwords
    k.setup_path = {"LDNDW"};
    LoopDesc loop;
    loop.name = "outputs4";
    loop.trips = n_out / 4;
    loop.body = {{"LDNDW", 6}, {"MPYU", 36}, {"ADD", 32}, {"STNDW", 4}, {"BDEC", 1}};
    loop.path = {"LDNDW", "MPYU", "ADD", "ADD", "ADD", "ADD", "STNDW"};
    loop.why = "header: 3x3 unrolled, 4 outputs per iteration, halfword multiplies (.M bound)";
    k.loops.push_back(loop);
    return k;
}

// IMGLIB-2 IMG_conv_3x3_i16_c16s: "4 output pixels are computed together. The mask values are
// loaded and packed as double words. Since 40-bit intermediates are used..." Per 4 outputs:
// 6 LDNDW, 36 MPYSU (signed mask x unsigned pixel), 32 40-bit ADD (.L only), 4 40-bit SHR,
// 2 PACK2, 1 STNDW.
KernelDesc img_conv_3x3_i16_c16s(int x_dim) {
    require(x_dim > 0 && x_dim % 4 == 0, "IMG_conv_3x3_i16_c16s: x_dim a multiple of 4");
    KernelDesc k;
    k.name = "IMG_conv_3x3_i16_c16s";
    k.setup_ops = {{"LDNDW", 3}, {"PACK2", 4}};
    k.setup_path = {"LDNDW", "PACK2"};
    LoopDesc loop;
    loop.name = "outputs4";
    loop.trips = x_dim / 4;
    loop.body = {{"LDNDW", 6}, {"MPYSU", 36}, {"ADD40", 32}, {"SHR40", 4},
                 {"PACK2", 2}, {"STNDW", 1},  {"BDEC", 1}};
    loop.path = {"LDNDW", "MPYSU", "ADD40", "ADD40", "ADD40", "ADD40", "SHR40", "PACK2", "STNDW"};
    loop.why = "header: 4 outputs together, 40-bit intermediates (.M and .L bound)";
    k.loops.push_back(loop);
    return k;
}

std::vector<ValidationRow> imglib_validation(const CostParams& params) {
    struct Case {
        std::string kernel, size, formula, source;
        int64_t published;
        std::function<KernelDesc()> describe;
    };
    std::vector<Case> cases;
    auto mad8 = [&](int sx, int sy) {
        cases.push_back({"IMG_mad_8x8", "sx=" + std::to_string(sx) + " sy=" + std::to_string(sy),
                         "cycles = 8 * sx * sy + 66", kImglib2, 8LL * sx * sy + 66,
                         [=] { return img_mad_8x8(sx, sy); }});
    };
    // quoted: 64x32 (16450), 4x4 (194); half and double of the first
    mad8(64, 32), mad8(4, 4), mad8(32, 16), mad8(128, 64);
    auto mad16 = [&](int h, int v) {
        cases.push_back({"IMG_mad_16x16", "h=" + std::to_string(h) + " v=" + std::to_string(v),
                         "38 * h * v + 20", kImglib2, 38LL * h * v + 20,
                         [=] { return img_mad_16x16(h, v); }});
    };
    mad16(4, 4), mad16(32, 32), mad16(2, 2), mad16(8, 8);
    cases.push_back(
        {"IMG_sad_16x16", "16x16", "67 cycles", kImglib2, 67, [] { return img_sad_16x16(); }});
    auto expand = [&](int n) {
        cases.push_back({"IMG_pix_expand", "n=" + std::to_string(n), "cycles = 3 * n/16 + 15",
                         kImglib1, 3LL * n / 16 + 15, [=] { return img_pix_expand(n); }});
    };
    expand(1072), expand(528), expand(2144);  // half of 1072 rounded down to a multiple of 16
    auto sat = [&](int n) {
        cases.push_back({"IMG_pix_sat", "pixels=" + std::to_string(n),
                         "cycles = (pixels / 16) * 3 + 13", kImglib1, (n / 16) * 3LL + 13,
                         [=] { return img_pix_sat(n); }});
    };
    sat(640), sat(320), sat(1280);
    auto sobel = [&](int cols, int rows) {
        cases.push_back(
            {"IMG_sobel_3x3_16", "cols=" + std::to_string(cols) + " rows=" + std::to_string(rows),
             "cycles = 15 * cols * (rows-2)/4 + 32", kImglib2, 15LL * cols * (rows - 2) / 4 + 32,
             [=] { return img_sobel_3x3_16(cols, rows); }});
    };
    sobel(128, 8), sobel(64, 4), sobel(256, 16);
    auto corr = [&](int n) {
        cases.push_back({"IMG_corr_3x3_i16_c16s", "n_out=" + std::to_string(n),
                         "cycles = 18 / 4 * n_out + 53", kImglib2, 18LL * n / 4 + 53,
                         [=] { return img_corr_3x3_i16_c16s(n); }});
    };
    corr(256), corr(128), corr(512);
    auto conv = [&](int x) {
        cases.push_back({"IMG_conv_3x3_i16_c16s", "x_dim=" + std::to_string(x), "34 + x_dim/4 * 18",
                         kImglib2, 34 + x / 4 * 18LL, [=] { return img_conv_3x3_i16_c16s(x); }});
    };
    conv(256), conv(128), conv(512);

    std::vector<ValidationRow> rows;
    for (const Case& c : cases) {
        ValidationRow r;
        r.kernel = c.kernel;
        r.size = c.size;
        r.formula = c.formula;
        r.source = c.source;
        r.published = c.published;
        r.predicted = predict_kernel(c.describe(), params).cpu_cycles;
        r.rel_error =
            static_cast<double>(r.predicted - r.published) / static_cast<double>(r.published);
        rows.push_back(r);
    }
    return rows;
}

}  // namespace dm642
