// The ranging kernels as C64x loop nests. Every body is written out per iteration the way a
// hand-optimised C64x implementation would structure it (packed SIMD where the data allows);
// docs/fidelity.md explains each choice. No constant here is fitted to a target time.
#include "models/c64x/ranging_costs.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace dm642 {

namespace {

int64_t ceil_div(int64_t a, int64_t b) {
    return (a + b - 1) / b;
}

int ceil_log2(int64_t n) {
    int d = 0;
    while ((int64_t{1} << d) < n)
        ++d;
    return d;
}

void check(bool ok, const std::string& what) {
    if (!ok)
        throw std::invalid_argument("ranging workload: " + what);
}

std::vector<std::string> repeat(const std::string& op, int n) {
    return std::vector<std::string>(static_cast<size_t>(std::max(0, n)), op);
}

std::vector<std::string> concat(std::vector<std::vector<std::string>> parts) {
    std::vector<std::string> out;
    for (auto& p : parts)
        out.insert(out.end(), p.begin(), p.end());
    return out;
}

MemLocation frame_location(const CostParams& cost) {
    return cost.frame_in_l2sram ? MemLocation::kL2Sram : MemLocation::kExternal;
}

// Separable Gaussian (paper eq. 3), both images, horizontal then vertical pass. Taps are 8-bit
// in Q8 and 8-bit pixels, so MPYU4 gives four 16-bit products per tap and ADD2 accumulates
// them (sum <= 255 * 256 fits 16 bits). 8 outputs per iteration: T loads (LDNDW at the T tap
// offsets for the horizontal pass, LDDW of T rows for the vertical one), 2T MPYU4, 4(T-1) ADD2,
// 4 ADD2 rounding, 4 SHRU2, 2 SPACKU4, STDW, BDEC. Symmetric taps are not folded (the folded
// form needs 16-bit unpacking first and saves no unit-bound cycles at T = 5).
KernelDesc gaussian_desc(const PipelineWorkload& w, const CostParams& cost) {
    const int taps = w.gauss_taps;
    check(taps >= 1 && taps % 2 == 1, "gauss_taps must be odd >= 1");
    KernelDesc k;
    k.name = "gaussian";
    const int64_t per_row = ceil_div(w.width, 8);
    for (const char* pass : {"horizontal", "vertical"}) {
        const bool horizontal = std::string(pass) == "horizontal";
        LoopDesc l;
        l.name = std::string(pass) + "_8px";
        l.trips = per_row;
        l.body = {{horizontal ? "LDNDW" : "LDDW", taps},
                  {"MPYU4", 2 * taps},
                  {"ADD2", 4 * (taps - 1) + 4},
                  {"SHRU2", 4},
                  {"SPACKU4", 2},
                  {"STDW", 1},
                  {"BDEC", 1}};
        l.path = concat({{horizontal ? "LDNDW" : "LDDW", "MPYU4"},
                         repeat("ADD2", ceil_log2(taps) + 1),
                         {"SHRU2", "SPACKU4", "STDW"}});
        l.outer_trips = 2 * int64_t{w.height};  // every row of both images
        l.outer_ops = {{"ADD", 2}, {"MVK", 1}};
        l.why = "8 px per iteration, MPYU4 + ADD2 on packed 16-bit sums";
        k.loops.push_back(l);
    }
    const int64_t image = int64_t{w.width} * w.height;
    const MemLocation where = frame_location(cost);
    k.streams = {{"images_in", 2 * image, 1, where, false},
                 {"tmp_out", 2 * image, 1, where, true},
                 {"tmp_in", 2 * image, 1, where, false},  // T-row band stays in L1D
                 {"smoothed_out", 2 * image, 1, where, true}};
    return k;
}

// Matching pre-filter, both images: clip(x-Sobel, -cap, cap) + cap on 8-bit pixels, 4 outputs
// per iteration in packed 16-bit: 6 LDNW (3 rows at offsets -1, +1), 12 UNPK to 16-bit, 6 SUB2
// (right - left per row), 6 ADD2 (1-2-1 weights), MIN2 + MAX2 per pair (clip), 2 ADD2 (+cap),
// SPACKU4, STW, BDEC. prefilter_cap == 0 is a copy: LDDW + STDW per 8 pixels.
KernelDesc prefilter_desc(const PipelineWorkload& w, const PipelineParams& p,
                          const CostParams& cost) {
    KernelDesc k;
    k.name = "prefilter";
    const int64_t image = int64_t{w.width} * w.height;
    LoopDesc l;
    if (p.prefilter_cap > 0) {
        l.name = "xsobel_4px";
        l.trips = ceil_div(w.width, 4);
        l.body = {{"LDNW", 6}, {"UNPKLU4", 6}, {"UNPKHU4", 6}, {"SUB2", 6}, {"ADD2", 8},
                  {"MIN2", 2}, {"MAX2", 2},    {"SPACKU4", 1}, {"STW", 1},  {"BDEC", 1}};
        l.path = {"LDNW", "UNPKLU4", "SUB2", "ADD2",    "ADD2",
                  "MIN2", "MAX2",    "ADD2", "SPACKU4", "STW"};
        l.why = "packed 16-bit x-Sobel, clipped; 4 px per iteration";
    } else {
        l.name = "copy_8px";
        l.trips = ceil_div(w.width, 8);
        l.body = {{"LDDW", 1}, {"STDW", 1}, {"BDEC", 1}};
        l.path = {"LDDW", "STDW"};
        l.why = "prefilter off: copy";
    }
    l.outer_trips = 2 * int64_t{w.height};
    l.outer_ops = {{"ADD", 2}};
    k.loops.push_back(l);
    const MemLocation where = frame_location(cost);
    k.streams = {{"smoothed_in", 2 * image, 1, where, false},
                 {"match_images_out", 2 * image, 1, where, true}};
    return k;
}

// Improved Sobel (8 directional 3x3 masks, magnitude = largest response, direction = its index)
// on the left image. Masks k and k+4 are negatives of each other, so 4 responses are computed,
// each (p + q) + 2r minus the same on the other side (ADD, ADDAH, ADD, ADDAH, SUB) in 32-bit;
// each of the 8 signed candidates is encoded as 8 * response + index with ADDAD (.D) so one
// MAX2 tree (7 per pixel; values fit 16 bits) gives magnitude (SHR 3) and direction (AND 7).
// 4 outputs per iteration: 3 LDNDW, 18 EXTU (bytes to words), 80 response ops, 32 ADDAD +
// 16 SUB (negation), 28 MAX2, 8 decode, 2 PACK2 + STDW (magnitudes), 3 packs + STW (directions).
KernelDesc sobel_desc(const PipelineWorkload& w, const CostParams& cost) {
    KernelDesc k;
    k.name = "sobel";
    LoopDesc l;
    l.name = "pixels4";
    l.trips = ceil_div(w.width, 4);
    l.body = {{"LDNDW", 3},  {"EXTU", 18},  {"ADD", 32},  {"ADDAH", 32}, {"SUB", 16},
              {"ADDAD", 32}, {"SUB", 16},   {"MAX2", 28}, {"SHR", 4},    {"AND", 4},
              {"PACK2", 4},  {"PACKL4", 1}, {"STDW", 1},  {"STW", 1},    {"BDEC", 1}};
    l.path = {"LDNDW", "EXTU", "ADD",  "ADDAH", "SUB",   "SUB", "ADDAD",
              "MAX2",  "MAX2", "MAX2", "SHR",   "PACK2", "STDW"};
    l.outer_trips = w.height;
    l.outer_ops = {{"ADD", 3}};
    l.why = "4 responses (k and k+4 are negatives), encoded 8r+k, MAX2 tree; 4 px per iteration";
    k.loops.push_back(l);
    const int64_t image = int64_t{w.width} * w.height;
    const MemLocation where = frame_location(cost);
    k.streams = {{"smoothed_in", image, 1, where, false},
                 {"magnitude_out", 2 * image, 1, where, true},
                 {"direction_out", image, 1, where, true}};
    return k;
}

// Feature selection on the left magnitude: (a) when the threshold is the image default
// (median magnitude clamped, kernels/pipeline.cpp), a histogram of the magnitudes clamped to
// 0..13 in 4 sub-histograms (breaks the load-add-store recurrence): per 4 pixels LDDW, 2 MIN2,
// 4 EXTU/SHRU, 4 LDW + 4 ADD + 4 STW; (b) the threshold pass, 8 pixels per iteration: 2 LDDW,
// 4 CMPGT2, 3 bit merges, 2 XPND4 (0/255 bytes), STDW, BITC4 + ADD (count); (c) compaction of
// the feature positions into a list for the matcher: per 4 pixels LDW, 4 EXTU (flags), 4
// conditional STH and 4 pointer ADDs (a loop-carried chain of 4).
KernelDesc features_desc(const PipelineWorkload& w, const PipelineParams& p,
                         const CostParams& cost) {
    KernelDesc k;
    k.name = "features";
    const int64_t image = int64_t{w.width} * w.height;
    if (p.edge_threshold <= 0) {
        LoopDesc h;
        h.name = "histogram_4px";
        h.trips = ceil_div(image, 4);
        h.body = {{"LDDW", 1}, {"MIN2", 2}, {"EXTU", 2}, {"SHRU", 2},
                  {"LDW", 4},  {"ADD", 4},  {"STW", 4},  {"BDEC", 1}};
        h.path = {"LDDW", "MIN2", "EXTU", "LDW", "ADD", "STW"};
        h.why = "4 sub-histograms of clamped magnitudes";
        k.loops.push_back(h);
        LoopDesc median;
        median.name = "median_scan";
        median.trips = 14;  // bins 0..13
        median.body = {{"LDW", 4}, {"ADD", 4}, {"CMPLT", 1}, {"MV", 1}, {"BDEC", 1}};
        median.path = {"LDW", "ADD", "ADD", "CMPLT", "MV"};
        median.recurrence_latency = 1;
        median.why = "cumulative count until half the pixels";
        k.loops.push_back(median);
    }
    LoopDesc t;
    t.name = "threshold_8px";
    t.trips = ceil_div(image, 8);
    t.body = {{"LDDW", 2}, {"CMPGT2", 4}, {"SHL", 2}, {"OR", 1},  {"XPND4", 2},
              {"STDW", 1}, {"BITC4", 1},  {"ADD", 1}, {"BDEC", 1}};
    t.path = {"LDDW", "CMPGT2", "SHL", "OR", "XPND4", "STDW"};
    t.recurrence_latency = 1;  // feature count
    t.why = "packed compare, XPND4 to a byte mask, BITC4 count";
    k.loops.push_back(t);
    LoopDesc c;
    c.name = "compact_4px";
    c.trips = ceil_div(image, 4);
    c.body = {{"LDW", 1}, {"EXTU", 4}, {"STH", 4}, {"ADD", 4}, {"ADD", 1}, {"BDEC", 1}};
    c.path = {"LDW", "EXTU", "STH"};
    c.recurrence_latency = 4;  // output pointer bumped once per feature flag
    c.why = "feature list for the matcher";
    k.loops.push_back(c);
    const MemLocation where = frame_location(cost);
    k.streams = {{"magnitude_in", 2 * image, p.edge_threshold <= 0 ? 2 : 1, where, false},
                 {"mask_out", image, 1, where, true},
                 {"mask_in", image, 1, where, false},
                 {"feature_list", 4 * w.feature_pixels, 1, where, true}};
    return k;
}

// The uniqueness test and the parabola's division, shared by both SAD methods: a loop per
// search over its stored costs, and a loop over the matched pixels.
void add_decision_loops(KernelDesc& k, int64_t searches, int64_t matches, const PipelineWorkload& w,
                        const PipelineParams& p, bool shares_outer) {
    if (p.uniqueness_pct > 0) {
        LoopDesc u;
        u.name = "uniqueness";
        u.trips = w.disparities;
        u.body = {{"LDW", 1},    {"SUB", 1}, {"ABS", 1}, {"CMPGTU", 1},
                  {"CMPLTU", 1}, {"AND", 1}, {"OR", 1},  {"BDEC", 1}};
        u.path = {"LDW", "CMPLTU", "AND", "OR"};
        u.recurrence_latency = 1;
        u.outer_trips = searches;
        u.shares_outer = shares_outer;
        u.outer_ops = {{"MPY", 1}, {"SHRU", 1}, {"MV", 1}, {"STH", 1}};
        u.outer_path = {"MPY", "SHRU"};  // threshold = best * (100 + pct) / 100
        u.why = "any cost below the threshold away from the minimum rejects the match";
        k.loops.push_back(u);
    }
    if (p.subpixel) {
        LoopDesc s;
        s.name = "subpixel";
        s.trips = matches;
        s.body = {{"LDW", 3},  {"SUB", 2},  {"ADD", 2}, {"SHL", 2}, {"ABS", 1},
                  {"SUBC", 8}, {"EXTU", 1}, {"SUB", 1}, {"MV", 1},  {"ADD", 1},
                  {"LDH", 1},  {"STH", 1},  {"BDEC", 1}};
        s.path = concat({{"LDW", "SUB", "ADD", "SHL", "ABS"},
                         repeat("SUBC", 8),
                         {"EXTU", "SUB", "ADD", "STH"}});
        s.why = "parabola through the minimum, 8-step SUBC division per match";
        k.loops.push_back(s);
    }
}

// SAD matching at the listed pixels: the direct form, per search and per disparity the whole
// W x W window, each row as ceil(W/4) words (the last word's spare bytes get weight 0 in the
// DOTPU4 that sums SUBABS4's four absolute differences): per disparity 2 ceil(W/4) W loads
// (reference and candidate rows, ceil(W/8) LDNDW each), W ceil(W/4) SUBABS4 + DOTPU4, an ADD tree,
// the running minimum (SUB, SHRU, 2 MV), STW of the cost (kept for the uniqueness test and the
// parabola), one pointer ADD, BDEC; a 2nd loop per search tests uniqueness over the stored
// costs; a 3rd loop over the matched pixels does the parabola's division (8-step SUBC: the
// offset is below 0.5 in Q8). Direct rather than running column sums because the work is at
// sparse features: running sums would cost per pixel of every row band whatever the number
// of features (docs/fidelity.md compares the two).
KernelDesc match_desc(const std::string& name, int64_t searches, int64_t matches,
                      const PipelineWorkload& w, const PipelineParams& p, const CostParams& cost) {
    check(w.window >= 1 && w.disparities >= 1, "window and disparities must be positive");
    KernelDesc k;
    k.name = name;
    const int words = static_cast<int>(ceil_div(w.window, 4));
    const int ad_words = words * w.window;
    LoopDesc d;
    d.name = "disparities";
    d.trips = w.disparities;
    d.body = {{"LDNDW", 2 * ceil_div(w.window, 8) * w.window},
              {"SUBABS4", ad_words},
              {"DOTPU4", ad_words},
              {"ADD", ad_words - 1},
              {"SUB", 1},
              {"SHRU", 1},
              {"MV", 2},
              {"STW", 1},
              {"ADD", 1},
              {"BDEC", 1}};
    d.path = concat({{"LDNDW", "SUBABS4", "DOTPU4"},
                     repeat("ADD", ceil_log2(ad_words)),
                     {"SUB", "SHRU", "MV"}});
    d.recurrence_latency = 3;  // best-cost chain SUB -> SHRU -> MV
    d.outer_trips = searches;
    // per search: load the packed position, row address (MPY by the pitch), 2 pointers, init
    d.outer_ops = {{"LDW", 1}, {"EXTU", 2}, {"MPY", 1}, {"ADD", 2}, {"MVK", 2}};
    d.outer_path = {"LDW", "EXTU", "MPY", "ADD"};
    d.why = "window fully unrolled per disparity (as IMG_mad_8x8), SUBABS4 + DOTPU4";
    k.loops.push_back(d);
    add_decision_loops(k, searches, matches, w, p, true);
    const int64_t image = int64_t{w.width} * w.height;
    const MemLocation where = frame_location(cost);
    // The W-row band of both images (2 * W * width bytes) stays in L1D while the searches walk
    // down the rows, so each image line is fetched once per frame.
    k.streams = {{"reference_image", image, 1, where, false},
                 {"candidate_image", image, 1, where, false},
                 {"search_list", 4 * searches, 1, where, false},
                 {"disparity_out", 2 * std::max<int64_t>(matches, 0), 1, where, true}};
    return k;
}

// SAD by running sums over every pixel (the box-filter form): per row and disparity, the
// column sums C_d(x) over the W rows are updated by the row entering and the row leaving
// (SUBABS4 of 4 pixels each, unpacked to 16-bit lanes, ADD2/SUB2), the window sum along x is
// the running difference C_d(x + W/2) - C_d(x - W/2 - 1) (a 4-lane prefix sum: 3 PACKLH2 +
// 3 ADD2 and a carry ADD2), and the minimum over d with its index is tracked per lane (MIN2,
// CMPGT2, XPND2 mask, AND/OR/XOR blend); the costs of the row are stored for the decision
// loops. 4 (x, d) evaluations per iteration. The right-reference minimum reuses the same row
// of costs (LDNDW at x + d, the same compare and blend), so "match_right" is only that pass.
KernelDesc match_running_desc(const std::string& name, bool right, int64_t searches,
                              int64_t matches, const PipelineWorkload& w, const PipelineParams& p,
                              const CostParams& cost) {
    KernelDesc k;
    k.name = name;
    const int64_t per_row = ceil_div(w.width, 4);
    const int64_t image = int64_t{w.width} * w.height;
    const int64_t row_costs = 2 * int64_t{w.width} * w.disparities;  // 16-bit costs of a row
    const MemLocation where = frame_location(cost);
    if (!right) {
        LoopDesc init;
        init.name = "column_init";
        init.trips = per_row;
        init.body = {{"LDNW", 2}, {"SUBABS4", 1}, {"UNPKLU4", 1}, {"UNPKHU4", 1},
                     {"ADD2", 2}, {"LDDW", 1},    {"STDW", 1},    {"BDEC", 1}};
        init.path = {"LDNW", "SUBABS4", "UNPKLU4", "ADD2", "STDW"};
        init.outer_trips = int64_t{w.disparities} * w.window;  // the first W rows
        init.outer_ops = {{"ADD", 2}};
        init.why = "column sums of the first window rows";
        k.loops.push_back(init);
        LoopDesc upd;
        upd.name = "row_update";
        upd.trips = per_row;
        // loads: entering and leaving rows of both images (4 LDNW), column sums (LDDW, STDW),
        // C at x + W/2 and x - W/2 - 1 (2 LDNDW), the row's costs (STDW)
        upd.body = {{"LDNW", 4},    {"LDDW", 1},    {"STDW", 2},  {"LDNDW", 2}, {"SUBABS4", 2},
                    {"UNPKLU4", 2}, {"UNPKHU4", 2}, {"ADD2", 2},  {"SUB2", 4},  {"PACKLH2", 3},
                    {"ADD2", 5},    {"CMPGT2", 2},  {"XPND2", 2}, {"AND", 2},   {"OR", 2},
                    {"XOR", 2},     {"MIN2", 2},    {"BDEC", 1}};
        upd.path = {"LDNW", "SUBABS4", "UNPKLU4", "ADD2",  "SUB2", "PACKLH2",
                    "ADD2", "ADD2",    "CMPGT2",  "XPND2", "AND",  "OR"};
        upd.recurrence_latency = 2;  // the carry lane of the running row sum
        upd.outer_trips = int64_t{w.height} * w.disparities;
        upd.outer_ops = {{"ADD", 3}, {"MVK", 1}};
        upd.why = "box filter: column update + running row sum + per-lane argmin, 4 px";
        k.loops.push_back(upd);
        k.streams = {{"reference_image", image, 1, where, false},
                     {"candidate_image", image, 1, where, false},
                     // the column sums (a 16-bit lane per x and d) and a row of costs live in
                     // L2 SRAM scratch: too big for L1D, re-read every row
                     {"column_sums", row_costs, w.height, MemLocation::kL2Sram, false},
                     {"row_costs", row_costs, w.height, MemLocation::kL2Sram, false},
                     {"disparity_out", 2 * std::max<int64_t>(matches, 0), 1, where, true}};
    } else {
        LoopDesc rmin;
        rmin.name = "right_min";
        rmin.trips = per_row;
        rmin.body = {{"LDNDW", 1}, {"CMPGT2", 2}, {"XPND2", 2}, {"AND", 2},
                     {"OR", 2},    {"XOR", 2},    {"MIN2", 2},  {"BDEC", 1}};
        rmin.path = {"LDNDW", "CMPGT2", "XPND2", "AND", "OR"};
        rmin.outer_trips = int64_t{w.height} * w.disparities;
        rmin.outer_ops = {{"ADD", 2}};
        rmin.why = "right-reference argmin over the same row of costs";
        k.loops.push_back(rmin);
        k.streams = {{"row_costs", row_costs, w.height, MemLocation::kL2Sram, false},
                     {"disparity_out", 2 * std::max<int64_t>(matches, 0), 1, where, true}};
    }
    add_decision_loops(k, searches, matches, w, p, false);
    return k;
}

// Confidence filter (eq. 11) on tiles of side R: per tile row, grey sums (DOTPU4 with ones and
// with itself: sum and sum of squares, 4 pixels each) over the row's ceil(R/4) words and the
// disparity sums over the valued pixels (16-bit Q4 values: CMPGT2 validity, XPND2 mask, AND,
// DOTP2 for sum of squares and sum, BITC4 count). Per tile the test var_g < thr * (var_d +
// delta) is cross-multiplied (no division: about a dozen MPY and adds), and a rejected tile's
// disparities are cleared with predicated STNDW (issued for every tile, as predicated code is).
KernelDesc confidence_desc(const PipelineWorkload& w, const PipelineParams& p,
                           const CostParams& cost) {
    KernelDesc k;
    k.name = "confidence";
    const int region = p.confidence_region > 0 ? p.confidence_region : ConfidenceParams{}.region;
    const int64_t grey_words = ceil_div(region, 4);
    const int64_t disp_words = ceil_div(region, 2);
    const int64_t disp_dwords = ceil_div(region, 4);
    LoopDesc r;
    r.name = "tile_rows";
    r.trips = region;
    r.body = {{"LDNDW", ceil_div(grey_words, 2) + disp_dwords},
              {"DOTPU4", 2 * grey_words},
              {"SHR2", disp_words},
              {"CMPGT2", disp_words},
              {"XPND2", disp_words},
              {"AND", disp_words},
              {"DOTP2", 2 * disp_words},
              {"BITC4", 1},
              {"ADD", 2 * grey_words + 2 * disp_words + 1},
              {"BDEC", 1}};
    r.path = {"LDNDW", "SHR2", "CMPGT2", "XPND2", "AND", "DOTP2", "ADD", "ADD"};
    r.recurrence_latency = 1;
    r.outer_trips = w.confidence_regions;
    r.outer_ops = {{"MPY", 12}, {"ADD", 6}, {"SUB", 3}, {"CMPLT", 1}, {"MVK", 6}};
    r.outer_path = {"MPY", "SUB", "MPY", "MPY", "ADD", "CMPLT"};
    r.why = "tile row: grey and disparity sums, then a division-free eq. 11 test per tile";
    k.loops.push_back(r);
    LoopDesc c;
    c.name = "tile_clear";
    c.trips = region;
    c.body = {{"STNDW", disp_dwords}, {"ADD", 1}, {"BDEC", 1}};
    c.path = {"STNDW"};
    c.outer_trips = w.confidence_regions;
    c.shares_outer = true;
    c.why = "predicated clear of a rejected tile";
    k.loops.push_back(c);
    const int64_t image = int64_t{w.width} * w.height;
    const MemLocation where = frame_location(cost);
    k.streams = {{"grey_in", image, 1, where, false},
                 {"disparity_in", 2 * image, 1, where, false},
                 {"disparity_out", 2 * image, 1, where, true}};
    return k;
}

// The mask of right-view pixels the left-right check will read: clear the mask (2 STDW per
// iteration) and mark x - round(d) for every left disparity (LDW position, LDH d, ADD/SHR
// rounding, SUB, STB).
KernelDesc lr_lookup_desc(const PipelineWorkload& w, const CostParams& cost) {
    KernelDesc k;
    k.name = "lr_lookup";
    const int64_t image = int64_t{w.width} * w.height;
    LoopDesc clear;
    clear.name = "clear_16px";
    clear.trips = ceil_div(image, 16);
    clear.body = {{"STDW", 2}, {"BDEC", 1}};
    clear.path = {"STDW"};
    k.loops.push_back(clear);
    LoopDesc mark;
    mark.name = "mark";
    mark.trips = w.valid_after_confidence;
    mark.body = {{"LDW", 1}, {"LDH", 1}, {"ADD", 2}, {"SHR", 1},
                 {"SUB", 1}, {"STB", 1}, {"BDEC", 1}};
    mark.path = {"LDW", "LDH", "ADD", "SHR", "SUB", "ADD", "STB"};
    k.loops.push_back(mark);
    const MemLocation where = frame_location(cost);
    k.streams = {{"mask_out", image, 1, where, true},
                 {"left_list", 4 * w.valid_after_confidence, 1, where, false}};
    return k;
}

// Left-right consistency (eq. 12-13) over the left disparities: LDW position, LDH d2, address
// of the right pixel (rounding ADD + SHR, SUB, ADDAH), LDH d1, SUB, ABS, CMPGTU, average
// (ADD, SHR), predicated MVK of "no value", STH.
KernelDesc left_right_desc(const PipelineWorkload& w, const CostParams& cost) {
    KernelDesc k;
    k.name = "left_right";
    LoopDesc l;
    l.name = "points";
    l.trips = w.valid_after_confidence;
    l.body = {{"LDW", 1}, {"LDH", 2},    {"ADD", 2}, {"SHR", 2}, {"SUB", 2}, {"ADDAH", 2},
              {"ABS", 1}, {"CMPGTU", 1}, {"MVK", 1}, {"STH", 1}, {"BDEC", 1}};
    l.path = {"LDW", "ADDAH", "LDH", "ADD",    "SHR", "SUB", "ADDAH",
              "LDH", "SUB",   "ABS", "CMPGTU", "MVK", "STH"};
    l.why = "one dependent lookup per left disparity";
    k.loops.push_back(l);
    const MemLocation where = frame_location(cost);
    const int64_t image = int64_t{w.width} * w.height;
    k.streams = {{"left_list", 4 * w.valid_after_confidence, 1, where, false},
                 {"right_disparity", 2 * image, 1, where, false},
                 {"disparity_out", 2 * w.valid_after_confidence, 1, where, true}};
    return k;
}

// Triangulation of every surviving point (eq. 8-10) and the range (median distance): C64x has
// no divide instruction (RCPSP is C67x only), so Z = L f / d is a 16-step SUBC division
// (Z < 2^16 in mm), pipelined across points; X, Y by MPY with 1/f in Q16 and a shift; the
// squared distance (3 MPYU, 2 ADD) goes to a list. The median is a quickselect over that list:
// expected (2 + 2 ln 2) n element visits (LDW, CMPLT, 2 predicated STW, pointer ADD); then one
// 16-step integer square root.
KernelDesc triangulation_desc(const PipelineWorkload& w, const CostParams& cost) {
    KernelDesc k;
    k.name = "triangulation";
    const int64_t n = w.valid_after_lr;
    LoopDesc t;
    t.name = "points";
    t.trips = n;
    t.body = {{"LDW", 1},  {"LDH", 1}, {"SUB", 2}, {"SHL", 1},  {"SUBC", 16},
              {"EXTU", 1}, {"MPY", 4}, {"SHR", 2}, {"MPYU", 3}, {"ADD", 2},
              {"STH", 3},  {"STW", 1}, {"BDEC", 1}};
    t.path = concat(
        {{"LDH", "SHL"}, repeat("SUBC", 16), {"EXTU", "MPY", "SHR", "MPYU", "ADD", "ADD", "STW"}});
    t.why = "16-step SUBC division per point, pipelined across points";
    k.loops.push_back(t);
    LoopDesc q;
    q.name = "quickselect";
    q.trips = static_cast<int64_t>(std::ceil((2.0 + 2.0 * std::log(2.0)) * static_cast<double>(n)));
    q.body = {{"LDW", 1}, {"CMPLT", 1}, {"STW", 2}, {"ADD", 1}, {"BDEC", 1}};
    q.path = {"LDW", "CMPLT", "STW"};
    q.recurrence_latency = 1;  // partition pointer
    q.why = "expected-case quickselect visits";
    k.loops.push_back(q);
    LoopDesc s;
    s.name = "isqrt";
    s.trips = n > 0 ? 16 : 0;
    s.body = {{"ADD", 1}, {"SUB", 1}, {"CMPGTU", 1}, {"MV", 1}, {"SHRU", 1}, {"BDEC", 1}};
    s.path = {"ADD", "CMPGTU", "MV"};
    s.recurrence_latency = 3;
    s.why = "bitwise integer square root of the median squared distance";
    k.loops.push_back(s);
    const MemLocation where = frame_location(cost);
    k.streams = {{"point_list", 6 * n, 1, where, false},
                 {"points_out", 10 * n, 1, where, true},
                 {"select", 4 * n, 3, where, false}};
    return k;
}

}  // namespace

int64_t RangingCost::cpu_cycles() const {
    int64_t sum = 0;
    for (const auto& k : kernels)
        sum += k.cost.cpu_cycles;
    return sum;
}

int64_t RangingCost::stall_cycles() const {
    int64_t sum = 0;
    for (const auto& k : kernels)
        sum += k.cost.stall_cycles;
    return sum;
}

const RangingKernelCost* RangingCost::find(const std::string& name) const {
    for (const auto& k : kernels)
        if (k.name == name)
            return &k;
    return nullptr;
}

namespace {

void check_workload(const PipelineWorkload& w) {
    check(w.width > 0 && w.height > 0, "width and height must be positive");
    check(w.feature_pixels >= 0 && w.left_searches >= 0 && w.right_searches >= 0 &&
              w.left_matches >= 0 && w.confidence_regions >= 0 && w.valid_after_confidence >= 0 &&
              w.valid_after_lr >= 0,
          "counts must not be negative");
}

// The kernels the firmware runs with these parameters, in its order.
std::vector<const char*> ranging_kernel_names(const PipelineParams& p) {
    std::vector<const char*> names = {"gaussian", "prefilter", "sobel", "features", "match_left"};
    if (p.confidence_threshold >= 0)
        names.push_back("confidence");
    if (p.lr_max_diff >= 0) {
        names.push_back("lr_lookup");
        names.push_back("match_right");
        names.push_back("left_right");
    }
    names.push_back("triangulation");
    return names;
}

// One kernel's description; the workload is checked by the caller. nullopt for a name that is
// not a ranging kernel.
std::optional<KernelDesc> describe_one(const PipelineWorkload& w, const PipelineParams& p,
                                       const CostParams& cost, const std::string& name) {
    if (name == "gaussian")
        return gaussian_desc(w, cost);
    if (name == "prefilter")
        return prefilter_desc(w, p, cost);
    if (name == "sobel")
        return sobel_desc(w, cost);
    if (name == "features")
        return features_desc(w, p, cost);
    if (name == "confidence")
        return confidence_desc(w, p, cost);
    if (name == "lr_lookup")
        return lr_lookup_desc(w, cost);
    if (name == "left_right")
        return left_right_desc(w, cost);
    if (name == "triangulation")
        return triangulation_desc(w, cost);
    if (name != "match_left" && name != "match_right")
        return std::nullopt;
    // The choice rests on the left search only: the firmware knows the feature count when
    // matching starts, not yet how many right searches the check will need. The same method
    // then serves the right reference, so a frame charged stage by stage stays consistent.
    const bool use_running =
        cost.sad_method == SadMethod::kRunning ||
        (cost.sad_method == SadMethod::kAuto &&
         predict_kernel(
             match_running_desc("match_left", false, w.left_searches, w.left_matches, w, p, cost),
             cost)
                 .total_cycles() <
             predict_kernel(match_desc("match_left", w.left_searches, w.left_matches, w, p, cost),
                            cost)
                 .total_cycles());
    if (name == "match_left") {
        return use_running ? match_running_desc("match_left", false, w.left_searches,
                                                w.left_matches, w, p, cost)
                           : match_desc("match_left", w.left_searches, w.left_matches, w, p, cost);
    }
    // Right matches are not in every workload; the subpixel loop runs per right search that
    // the check can use, bounded by the searches themselves.
    const int64_t right_matches = std::min(w.right_searches, w.valid_after_confidence);
    return use_running ? match_running_desc("match_right", true, w.right_searches, right_matches, w,
                                            p, cost)
                       : match_desc("match_right", w.right_searches, right_matches, w, p, cost);
}

}  // namespace

std::vector<KernelDesc> describe_ranging(const PipelineWorkload& w, const PipelineParams& p,
                                         const CostParams& cost) {
    check_workload(w);
    std::vector<KernelDesc> out;
    for (const char* name : ranging_kernel_names(p))
        out.push_back(*describe_one(w, p, cost, name));
    return out;
}

namespace {

RangingKernelCost ranging_kernel_cost(const KernelDesc& k, const PipelineWorkload& w,
                                      const CostParams& cost) {
    RangingKernelCost rk;
    rk.name = k.name;
    rk.cost = predict_kernel(k, cost);
    if (k.name == "match_left") {
        rk.trips = w.left_searches, rk.trip_basis = "searches";
    } else if (k.name == "match_right") {
        rk.trips = w.right_searches, rk.trip_basis = "searches";
    } else if (k.name == "confidence") {
        rk.trips = w.confidence_regions, rk.trip_basis = "regions";
    } else if (k.name == "left_right" || k.name == "lr_lookup") {
        rk.trips = w.valid_after_confidence, rk.trip_basis = "disparities";
    } else if (k.name == "triangulation") {
        rk.trips = w.valid_after_lr, rk.trip_basis = "points";
    } else {
        rk.trips = int64_t{w.width} * w.height, rk.trip_basis = "pixels";
    }
    return rk;
}

}  // namespace

RangingCost predict_ranging_cost(const PipelineWorkload& w, const PipelineParams& p,
                                 const CostParams& cost) {
    RangingCost r;
    for (const KernelDesc& k : describe_ranging(w, p, cost))
        r.kernels.push_back(ranging_kernel_cost(k, w, cost));
    return r;
}

std::optional<RangingKernelCost> predict_ranging_kernel(const PipelineWorkload& w,
                                                        const PipelineParams& p,
                                                        const CostParams& cost,
                                                        const std::string& name) {
    check_workload(w);
    const std::vector<const char*> names = ranging_kernel_names(p);
    if (std::find(names.begin(), names.end(), name) == names.end())
        return std::nullopt;
    return ranging_kernel_cost(*describe_one(w, p, cost, name), w, cost);
}

PipelineWorkload synthetic_workload(const PipelineParams& p, int width, int height,
                                    double feature_fraction, const SyntheticRatios& ratios) {
    check(width > 0 && height > 0, "width and height must be positive");
    check(feature_fraction >= 0 && feature_fraction <= 1, "feature fraction must be in [0, 1]");
    PipelineWorkload w;
    w.width = width;
    w.height = height;
    w.gauss_taps = p.gauss_size;
    w.window = p.window;
    w.disparities = p.max_disparity - p.min_disparity + 1;
    const double pixels = static_cast<double>(width) * height;
    auto count = [](double v) { return static_cast<int64_t>(std::llround(v)); };
    w.feature_pixels = count(feature_fraction * pixels);
    w.left_searches = w.feature_pixels;
    w.left_matches = count(ratios.match_per_search * w.left_searches);
    const int region = p.confidence_region > 0 ? p.confidence_region : ConfidenceParams{}.region;
    w.confidence_regions = ceil_div(width, region) * ceil_div(height, region);
    w.valid_after_confidence = count(ratios.confident_per_search * w.left_searches);
    w.right_searches = count(ratios.right_per_confident * w.valid_after_confidence);
    w.valid_after_lr = count(ratios.lr_valid_per_search * w.left_searches);
    return w;
}

}  // namespace dm642
