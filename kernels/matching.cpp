#include "kernels/matching.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "kernels/errors.h"
#include "kernels/pipeline.h"

namespace dm642 {

namespace {

void check_inputs(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                  const MatchParams& p) {
    if (left.empty() || right.empty())
        throw_input_error("", "match", "empty image");
    if (left.type() != CV_8UC1 || right.type() != CV_8UC1) {
        throw_input_error("", "match", "images must be 8-bit single channel (CV_8UC1)");
    }
    if (left.size() != right.size()) {
        throw_input_error("", "match",
                          "left " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                              " and right " + std::to_string(right.cols) + "x" +
                              std::to_string(right.rows) + " differ in size");
    }
    if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != left.size())) {
        throw_input_error("", "match.mask", "expected CV_8UC1 of the image size");
    }
    if (p.window < 3 || p.window % 2 == 0) {
        throw_input_error("", "algo.window",
                          std::to_string(p.window) + " is not an odd window >= 3");
    }
    if (p.min_disparity < 0) {
        throw_input_error("", "algo.min_disparity",
                          std::to_string(p.min_disparity) + " is negative; expected >= 0");
    }
    if (p.min_disparity > p.max_disparity) {
        throw_input_error("", "algo.max_disparity",
                          std::to_string(p.max_disparity) + " is below algo.min_disparity " +
                              std::to_string(p.min_disparity));
    }
    if (p.uniqueness_pct < 0) {
        throw_input_error("", "algo.uniqueness_pct",
                          std::to_string(p.uniqueness_pct) + " is negative; expected >= 0");
    }
}

// max - min compiles to pmaxub / pminub / psubb on 16 lanes.
inline uint8_t absdiff(uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::max(a, b) - std::min(a, b));
}

// Number of disparities the search at column x may evaluate: those whose window lies inside
// the other image (min..max clipped); <= 0 means no search at all.
inline int range_count(int x, int width, int r, const MatchParams& p, MatchReference ref) {
    const int hi = ref == MatchReference::kLeft ? std::min(p.max_disparity, x - r)
                                                : std::min(p.max_disparity, width - 1 - r - x);
    return hi - p.min_disparity + 1;
}

// The decision shared by the fast path and the reference, so both differ only in how the
// costs were summed: first minimum, uniqueness test, parabola refinement.
template <typename T>
bool choose_disparity(const T* cost, int n, const MatchParams& p, float& disparity,
                      int32_t& best_cost) {
    T m = cost[0];
    for (int k = 1; k < n; ++k)
        m = std::min(m, cost[k]);
    int best = 0;
    while (cost[best] != m)
        ++best;
    if (p.uniqueness_pct > 0) {
        // cost * 100 <= m * (100 + u)  <=>  cost <= floor(m * (100 + u) / 100) for integers;
        // clamped to T (every cost is <= max T) so the count below runs in T-wide lanes.
        const int64_t limit = static_cast<int64_t>(m) * (100 + p.uniqueness_pct) / 100;
        const T lim = static_cast<T>(
            std::min<int64_t>(limit, static_cast<int64_t>(std::numeric_limits<T>::max())));
        int close = 0;
        for (int k = 0; k < n; ++k)
            close += cost[k] <= lim ? 1 : 0;
        // best itself and its two neighbours may be close; anything else is a rival minimum.
        for (int k = std::max(0, best - 1); k <= std::min(n - 1, best + 1); ++k)
            close -= cost[k] <= lim ? 1 : 0;
        if (close > 0)
            return false;
    }
    disparity = static_cast<float>(p.min_disparity + best);
    if (p.subpixel && best > 0 && best < n - 1) {
        disparity += parabola_offset(static_cast<int32_t>(cost[best - 1]), static_cast<int32_t>(m),
                                     static_cast<int32_t>(cost[best + 1]));
    }
    best_cost = static_cast<int32_t>(m);
    return true;
}

#if defined(__SSE2__)
// choose_disparity for 16-bit signed sums, with SSE2 (pminsw has no unsigned 16-bit form in
// SSE2, hence the signed path when the sums fit in 15 bits). cost holds a multiple of 8
// entries; lanes >= n are masked out. Same decisions as the generic template, which the tests
// check against the brute-force reference.
bool choose_disparity_sse2(const int16_t* cost, int n, const MatchParams& p, float& disparity,
                           int32_t& best_cost) {
    constexpr int kMaxVectors = 8;  // 64 lanes: one bit each in a uint64_t
    const int nv = (n + 7) / 8;
    if (nv > kMaxVectors)
        return choose_disparity(cost, n, p, disparity, best_cost);
    // Lanes at or beyond n read padding: force them to the largest value (and pad the vector
    // list to an even count with all-largest vectors, so they pack in pairs).
    const __m128i lane = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
    const __m128i big = _mm_set1_epi16(std::numeric_limits<int16_t>::max());
    __m128i v[kMaxVectors];
    for (int j = 0; j < nv; ++j)
        v[j] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cost + 8 * j));
    const __m128i tail_valid =
        _mm_cmpgt_epi16(_mm_set1_epi16(static_cast<int16_t>(n - 8 * (nv - 1))), lane);
    v[nv - 1] =
        _mm_or_si128(_mm_and_si128(tail_valid, v[nv - 1]), _mm_andnot_si128(tail_valid, big));
    const int np = (nv + 1) / 2;
    if (nv % 2 != 0)
        v[nv] = big;
    __m128i mn = v[0];
    for (int j = 1; j < nv; ++j)
        mn = _mm_min_epi16(mn, v[j]);
    mn = _mm_min_epi16(mn, _mm_shuffle_epi32(mn, _MM_SHUFFLE(1, 0, 3, 2)));
    mn = _mm_min_epi16(mn, _mm_shuffle_epi32(mn, _MM_SHUFFLE(2, 3, 0, 1)));
    mn = _mm_min_epi16(mn, _mm_shufflelo_epi16(_mm_shufflehi_epi16(mn, 0xB1), 0xB1));
    const int16_t m = static_cast<int16_t>(_mm_cvtsi128_si32(mn));
    // One bit per lane: packs turns two 16-bit masks into 16 bytes, movemask into 16 bits.
    uint64_t equal = 0;
    for (int q = 0; q < np; ++q) {
        const __m128i e =
            _mm_packs_epi16(_mm_cmpeq_epi16(v[2 * q], mn), _mm_cmpeq_epi16(v[2 * q + 1], mn));
        equal |= static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(e))) << (16 * q);
    }
    // A padding lane equals m only if m is the largest value; real lanes come first anyway.
    const int best = __builtin_ctzll(equal);
    if (p.uniqueness_pct > 0) {
        const int64_t limit = static_cast<int64_t>(m) * (100 + p.uniqueness_pct) / 100;
        const int16_t lim = static_cast<int16_t>(std::min<int64_t>(limit, 32767));
        const __m128i limv = _mm_set1_epi16(lim);
        uint64_t close = 0;
        for (int q = 0; q < np; ++q) {
            const __m128i gt = _mm_packs_epi16(_mm_cmpgt_epi16(v[2 * q], limv),
                                               _mm_cmpgt_epi16(v[2 * q + 1], limv));
            close |= static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(gt)) ^ 0xFFFFu)
                     << (16 * q);
        }
        // Only lanes < n count (padding lanes hold the largest value, which is <= lim only when
        // lim is the largest value too).
        if (n < 64)
            close &= (uint64_t{1} << n) - 1;
        // best - 1 .. best + 1 may be close to the minimum; any other close lane is a rival.
        uint64_t near = uint64_t{1} << best;
        if (best > 0)
            near |= uint64_t{1} << (best - 1);
        if (best < 63)
            near |= uint64_t{1} << (best + 1);
        if ((close & ~near) != 0)
            return false;
    }
    disparity = static_cast<float>(p.min_disparity + best);
    if (p.subpixel && best > 0 && best < n - 1) {
        disparity += parabola_offset(cost[best - 1], m, cost[best + 1]);
    }
    best_cost = m;
    return true;
}
#endif

template <typename T>
inline bool choose_fast(const T* cost, int n, const MatchParams& p, float& disparity,
                        int32_t& best_cost) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<T, int16_t>) {
        return choose_disparity_sse2(cost, n, p, disparity, best_cost);
    }
#endif
    return choose_disparity(cost, n, p, disparity, best_cost);
}

void init_outputs(const cv::Mat& ref, cv::Mat& disparity, cv::Mat* min_cost) {
    disparity.create(ref.size(), CV_32FC1);
    disparity.setTo(kNoDisparity);
    if (min_cost != nullptr) {
        min_cost->create(ref.size(), CV_32SC1);
        min_cost->setTo(-1);
    }
}

// One row down for one column: cs[k] += |ai - bi[k]| - |ao - bo[k]| for k < dp (a multiple of
// 16). The 15-bit case is written out in SSE2 (absolute differences on 16 bytes at once, then
// widened); the others are left to the auto-vectoriser.
template <typename T>
inline void slide_column(T* __restrict cs, const uint8_t* __restrict bi,
                         const uint8_t* __restrict bo, uint8_t ai, uint8_t ao, int dp) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<T, int16_t>) {
        const __m128i va = _mm_set1_epi8(static_cast<char>(ai));
        const __m128i vo = _mm_set1_epi8(static_cast<char>(ao));
        const __m128i zero = _mm_setzero_si128();
        for (int k = 0; k < dp; k += 16) {
            const __m128i b1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bi + k));
            const __m128i b2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bo + k));
            const __m128i d1 = _mm_or_si128(_mm_subs_epu8(va, b1), _mm_subs_epu8(b1, va));
            const __m128i d2 = _mm_or_si128(_mm_subs_epu8(vo, b2), _mm_subs_epu8(b2, vo));
            __m128i* c = reinterpret_cast<__m128i*>(cs + k);
            __m128i c0 = _mm_loadu_si128(c);
            __m128i c1 = _mm_loadu_si128(c + 1);
            c0 = _mm_sub_epi16(_mm_add_epi16(c0, _mm_unpacklo_epi8(d1, zero)),
                               _mm_unpacklo_epi8(d2, zero));
            c1 = _mm_sub_epi16(_mm_add_epi16(c1, _mm_unpackhi_epi8(d1, zero)),
                               _mm_unpackhi_epi8(d2, zero));
            _mm_storeu_si128(c, c0);
            _mm_storeu_si128(c + 1, c1);
        }
        return;
    }
#endif
    for (int k = 0; k < dp; ++k)
        cs[k] = static_cast<T>(cs[k] + absdiff(ai, bi[k]) - absdiff(ao, bo[k]));
}

// Incremental box sums. For each reference column x and disparity index k the column sum over
// the window's rows is kept in colsum[x * dp + k] and slid down one row at a time (one pixel
// in, one out); the window sum is then slid along x (one column in, one out). Both inner loops
// run over k with unit stride, which GCC vectorises at -O3 (16-bit lanes for T = uint16_t).
// The other image is copied into rows padded to w + max + dp bytes (zero beyond the image,
// reversed for the left reference) so that the pixel at disparity min + k is always row[o + k]
// and the loops need no bounds test; sums that touch the padding belong to disparities outside
// the clipped range and are never read. Unsigned wrap-around is harmless: every sum that is
// read is a true SAD, which fits in T.
template <typename T>
MatchStats match_fast(const cv::Mat& ref, const cv::Mat& other, const cv::Mat& mask,
                      const MatchParams& p, MatchReference reference, cv::Mat& disparity,
                      cv::Mat* min_cost, cv::Mat* right, MatchStats* right_stats) {
    MatchStats stats;
    const int w = ref.cols;
    const int h = ref.rows;
    const int r = p.window / 2;
    if (w < p.window || h < p.window)
        return stats;
    const int nd = p.max_disparity - p.min_disparity + 1;
    const int dp = (nd + 15) / 16 * 16;
    const int lp = w + p.max_disparity + dp;
    const bool left_ref = reference == MatchReference::kLeft;

    // A ring of window + 1 padded rows holds every row the vertical slide touches.
    const int ring = p.window + 1;
    std::vector<uint8_t> padded(static_cast<size_t>(ring) * lp, 0);
    auto padded_row = [&](int y) { return padded.data() + static_cast<size_t>(y % ring) * lp; };
    auto load_row = [&](int y) {
        const uint8_t* src = other.ptr<uint8_t>(y);
        uint8_t* dst = padded_row(y);
        if (left_ref) {
            for (int j = 0; j < w; ++j)
                dst[j] = src[w - 1 - j];
        } else {
            std::copy(src, src + w, dst);
        }
    };
    // Offset in a padded row of the other pixel at disparity min for reference column x.
    auto offset = [&](int x) {
        return left_ref ? w - 1 - x + p.min_disparity : x + p.min_disparity;
    };

    std::vector<T> colsum(static_cast<size_t>(w) * dp, 0);
    std::vector<T> vol(static_cast<size_t>(w) * dp, 0);
    std::vector<T> gathered(dp, 0);
    std::vector<uint8_t> wanted(w, 0);
    for (int row = 0; row < p.window; ++row) {
        const uint8_t* a = ref.ptr<uint8_t>(row);
        load_row(row);
        const uint8_t* prow = padded_row(row);
        for (int x = 0; x < w; ++x) {
            const uint8_t av = a[x];
            const uint8_t* b = prow + offset(x);
            T* cs = colsum.data() + static_cast<size_t>(x) * dp;
            for (int k = 0; k < dp; ++k)
                cs[k] = static_cast<T>(cs[k] + absdiff(av, b[k]));
        }
    }

    for (int y = r; y < h - r; ++y) {
        // The column slide (one row down) and the window slide (one column right) run in one
        // pass over x, so the column sums a window needs are still in L1 when it reads them.
        const bool slide = y > r;
        const uint8_t* a_in = slide ? ref.ptr<uint8_t>(y + r) : nullptr;
        const uint8_t* a_out = slide ? ref.ptr<uint8_t>(y - r - 1) : nullptr;
        if (slide)
            load_row(y + r);
        const uint8_t* p_in = padded_row(y + r);
        const uint8_t* p_out = slide ? padded_row(y - r - 1) : nullptr;
        auto slide_to = [&](int x) {
            if (slide) {
                slide_column(colsum.data() + static_cast<size_t>(x) * dp, p_in + offset(x),
                             p_out + offset(x), a_in[x], a_out[x], dp);
            }
        };
        // Only the span between the first and the last wanted pixel of the row is swept, or
        // the whole row when the right map is derived from it.
        int x0 = r;
        int x1 = w - 1 - r;
        const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
        if (m != nullptr) {
            while (x0 <= x1 && m[x0] == 0)
                ++x0;
            while (x1 >= x0 && m[x1] == 0)
                --x1;
            if (x0 > x1) {
                for (int x = 0; x < w; ++x)
                    slide_to(x);
                continue;
            }
        }
        const int s0 = right != nullptr ? r : x0;
        const int s1 = right != nullptr ? w - 1 - r : x1;
        float* out = disparity.ptr<float>(y);
        int32_t* out_cost = min_cost != nullptr ? min_cost->ptr<int32_t>(y) : nullptr;
        auto search = [&](int x, const T* box) {
            if (x < x0 || x > x1 || (m != nullptr && m[x] == 0))
                return;
            const int n = range_count(x, w, r, p, reference);
            if (n <= 0)
                return;
            ++stats.searches;
            float d = 0;
            int32_t c = 0;
            if (choose_fast(box, n, p, d, c)) {
                ++stats.matches;
                out[x] = d;
                if (out_cost != nullptr)
                    out_cost[x] = c;
            }
        };
        for (int x = 0; x <= s0 + r; ++x)
            slide_to(x);
        // vol[x * dp + k]: the window SAD at (x, y) and disparity min + k, slid along x.
        T* v0 = vol.data() + static_cast<size_t>(s0) * dp;
        std::fill(v0, v0 + dp, T{0});
        for (int x = s0 - r; x <= s0 + r; ++x) {
            const T* cs = colsum.data() + static_cast<size_t>(x) * dp;
            for (int k = 0; k < dp; ++k)
                v0[k] = static_cast<T>(v0[k] + cs[k]);
        }
        search(s0, v0);
        for (int x = s0 + 1; x <= s1; ++x) {
            slide_to(x + r);
            const T* __restrict box_prev = vol.data() + static_cast<size_t>(x - 1) * dp;
            T* __restrict box = vol.data() + static_cast<size_t>(x) * dp;
            const T* __restrict cs_in = colsum.data() + static_cast<size_t>(x + r) * dp;
            const T* __restrict cs_out = colsum.data() + static_cast<size_t>(x - r - 1) * dp;
            for (int k = 0; k < dp; ++k)
                box[k] = static_cast<T>(box_prev[k] + cs_in[k] - cs_out[k]);
            search(x, box);
        }
        for (int x = s1 + r + 1; x < w; ++x)
            slide_to(x);
        if (right == nullptr)
            continue;
        // Right view from the same sums: SAD_right(xr, d) = SAD_left(xr + d, d), searched only
        // at the columns the left-right check will read.
        std::fill(wanted.begin(), wanted.end(), uint8_t{0});
        for (int x = x0; x <= x1; ++x) {
            if (out[x] < 0)
                continue;
            const int xr = x - static_cast<int>(std::lround(out[x]));
            if (xr >= 0 && xr < w)
                wanted[xr] = 1;
        }
        float* rout = right->ptr<float>(y);
        for (int xr = r; xr < w - r; ++xr) {
            if (wanted[xr] == 0)
                continue;
            const int n = range_count(xr, w, r, p, MatchReference::kRight);
            if (n <= 0)
                continue;
            ++right_stats->searches;
            const T* base = vol.data() + static_cast<size_t>(xr + p.min_disparity) * dp;
            T* g = gathered.data();
            const size_t step = static_cast<size_t>(dp) + 1;
            int k = 0;
            for (; k + 4 <= n; k += 4, base += 4 * step) {
                g[k] = base[0];
                g[k + 1] = base[step];
                g[k + 2] = base[2 * step];
                g[k + 3] = base[3 * step];
            }
            for (; k < n; ++k, base += step)
                g[k] = *base;
            float d = 0;
            int32_t c = 0;
            if (choose_fast(gathered.data(), n, p, d, c)) {
                ++right_stats->matches;
                rout[xr] = d;
            }
        }
    }
    return stats;
}

#if defined(__SSE2__)
// The pipeline's case (15-bit sums, both views) with the winner selection vectorised across
// pixels instead of across disparities. The sweep is match_fast's (column slide, then window
// slide along x, disparity as the unit-stride lane) on rows padded to a multiple of 8
// disparities; every 8 columns the 8 window-sum vectors are transposed (8 x 8 int16) into a
// disparity-major row table vt[k * stride + x]. In that layout both views read contiguous
// lanes: the left view at x..x+7 reads vt[k][x..x+7], the right view at xr..xr+7 reads the
// diagonal vt[k][xr + min + k ..] (one unaligned load per disparity). The selection runs a
// minimum over k on 8 pixels at once, then the first index holding it and the count of costs
// above the uniqueness limit in a second pass over the same (L1-resident) costs; the
// neighbours of the minimum and the sub-pixel fit are settled per pixel. Same decisions as
// choose_disparity, lane by lane (tests: fast == reference, both == separate).
namespace both_sse2 {

struct Lanes {
    alignas(16) int16_t min[8];
    alignas(16) int16_t idx[8];
    alignas(16) int16_t gt[8];
    alignas(16) int16_t lim[8];
};

// Costs of 8 pixels at disparity index k: base + k * step. kmax[l] is lane l's last valid
// index (costs beyond it are padding and count as the largest value); 0..klo is valid in every
// lane, klo < khi only near the borders.
inline void select8(const int16_t* base, ptrdiff_t step, int klo, int khi, const int16_t* kmax,
                    int uniqueness_pct, Lanes& out) {
    const __m128i big = _mm_set1_epi16(std::numeric_limits<int16_t>::max());
    const __m128i one = _mm_set1_epi16(1);
    const __m128i zero = _mm_setzero_si128();
    const __m128i kmaxv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kmax));
    // Pass 1: the minimum of each lane.
    __m128i mn0 = big;
    __m128i mn1 = big;
    const int16_t* q = base;
    int k = 0;
    for (; k + 1 <= klo; k += 2, q += 2 * step) {
        mn0 = _mm_min_epi16(mn0, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q)));
        mn1 = _mm_min_epi16(mn1, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + step)));
    }
    for (; k <= klo; ++k, q += step)
        mn0 = _mm_min_epi16(mn0, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q)));
    __m128i mn = _mm_min_epi16(mn0, mn1);
    __m128i kv = _mm_set1_epi16(static_cast<int16_t>(k));
    for (; k <= khi; ++k, q += step) {
        const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
        const __m128i invalid = _mm_cmpgt_epi16(kv, kmaxv);
        mn = _mm_min_epi16(
            mn, _mm_or_si128(_mm_and_si128(invalid, big), _mm_andnot_si128(invalid, raw)));
        kv = _mm_add_epi16(kv, one);
    }
    _mm_store_si128(reinterpret_cast<__m128i*>(out.min), mn);
    // Pass 2: the first index holding the minimum (idx counts the indices before the first
    // equality) and, for the uniqueness test, how many of 0..khi are above the limit (padding
    // counts as above).
    const int u = std::max(0, uniqueness_pct);
    __m128i limv;
    if (u <= 60000) {
        // min(floor(min * (100 + u) / 100), 32767) in 8 lanes: the product (< 2^31) from the
        // 16-bit halves, the quotient by a double division truncated, which is exact: a
        // quotient of integers below 2^31 by 100 is an integer or at least 0.01 away from one,
        // far beyond the division's rounding error; packs saturates to 32767.
        const __m128i f = _mm_set1_epi16(static_cast<int16_t>(100 + u));
        const __m128i lo = _mm_mullo_epi16(mn, f);
        const __m128i hi = _mm_mulhi_epu16(mn, f);
        const __m128d hundred = _mm_set1_pd(100.0);
        auto div100 = [&](__m128i prod) {  // 4 int32 lanes
            const __m128i q0 = _mm_cvttpd_epi32(_mm_div_pd(_mm_cvtepi32_pd(prod), hundred));
            const __m128i q1 = _mm_cvttpd_epi32(_mm_div_pd(
                _mm_cvtepi32_pd(_mm_shuffle_epi32(prod, _MM_SHUFFLE(1, 0, 3, 2))), hundred));
            return _mm_unpacklo_epi64(q0, q1);
        };
        limv =
            _mm_packs_epi32(div100(_mm_unpacklo_epi16(lo, hi)), div100(_mm_unpackhi_epi16(lo, hi)));
        _mm_store_si128(reinterpret_cast<__m128i*>(out.lim), limv);
    } else {
        for (int l = 0; l < 8; ++l) {
            const int64_t limit = static_cast<int64_t>(out.min[l]) * (100 + u) / 100;
            out.lim[l] = static_cast<int16_t>(std::min<int64_t>(limit, 32767));
        }
        limv = _mm_load_si128(reinterpret_cast<const __m128i*>(out.lim));
    }
    __m128i gt = zero;
    __m128i seen = zero;
    __m128i idx = zero;
    q = base;
    k = 0;
    for (; k <= klo; ++k, q += step) {
        const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
        gt = _mm_sub_epi16(gt, _mm_cmpgt_epi16(c, limv));
        seen = _mm_or_si128(seen, _mm_cmpeq_epi16(c, mn));
        idx = _mm_sub_epi16(idx, _mm_cmpeq_epi16(seen, zero));
    }
    kv = _mm_set1_epi16(static_cast<int16_t>(k));
    for (; k <= khi; ++k, q += step) {
        const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
        const __m128i invalid = _mm_cmpgt_epi16(kv, kmaxv);
        gt = _mm_sub_epi16(gt, _mm_or_si128(_mm_cmpgt_epi16(raw, limv), invalid));
        // A padding lane never counts as the minimum (a real index always holds it first).
        seen = _mm_or_si128(seen, _mm_andnot_si128(invalid, _mm_cmpeq_epi16(raw, mn)));
        idx = _mm_sub_epi16(idx, _mm_cmpeq_epi16(seen, zero));
        kv = _mm_add_epi16(kv, one);
    }
    _mm_store_si128(reinterpret_cast<__m128i*>(out.idx), idx);
    _mm_store_si128(reinterpret_cast<__m128i*>(out.gt), gt);
}

// One row down for one column, dp a multiple of 8.
inline void slide_column(int16_t* __restrict cs, const uint8_t* __restrict bi,
                         const uint8_t* __restrict bo, uint8_t ai, uint8_t ao, int dp) {
    const __m128i va = _mm_set1_epi8(static_cast<char>(ai));
    const __m128i vo = _mm_set1_epi8(static_cast<char>(ao));
    const __m128i zero = _mm_setzero_si128();
    int k = 0;
    for (; k + 16 <= dp; k += 16) {
        const __m128i b1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bi + k));
        const __m128i b2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bo + k));
        const __m128i d1 = _mm_or_si128(_mm_subs_epu8(va, b1), _mm_subs_epu8(b1, va));
        const __m128i d2 = _mm_or_si128(_mm_subs_epu8(vo, b2), _mm_subs_epu8(b2, vo));
        __m128i* c = reinterpret_cast<__m128i*>(cs + k);
        __m128i c0 = _mm_loadu_si128(c);
        __m128i c1 = _mm_loadu_si128(c + 1);
        c0 = _mm_sub_epi16(_mm_add_epi16(c0, _mm_unpacklo_epi8(d1, zero)),
                           _mm_unpacklo_epi8(d2, zero));
        c1 = _mm_sub_epi16(_mm_add_epi16(c1, _mm_unpackhi_epi8(d1, zero)),
                           _mm_unpackhi_epi8(d2, zero));
        _mm_storeu_si128(c, c0);
        _mm_storeu_si128(c + 1, c1);
    }
    if (k < dp) {
        const __m128i b1 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(bi + k));
        const __m128i b2 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(bo + k));
        const __m128i d1 = _mm_or_si128(_mm_subs_epu8(va, b1), _mm_subs_epu8(b1, va));
        const __m128i d2 = _mm_or_si128(_mm_subs_epu8(vo, b2), _mm_subs_epu8(b2, vo));
        __m128i* c = reinterpret_cast<__m128i*>(cs + k);
        const __m128i c0 = _mm_loadu_si128(c);
        _mm_storeu_si128(c, _mm_sub_epi16(_mm_add_epi16(c0, _mm_unpacklo_epi8(d1, zero)),
                                          _mm_unpacklo_epi8(d2, zero)));
    }
}

// rows[l] (8 int16 each, l = 0..7) -> out[j * stride] (8 int16 each, j = 0..7).
inline void transpose8(const int16_t* rows, ptrdiff_t row_step, int16_t* out, ptrdiff_t stride) {
    __m128i r[8];
    for (int l = 0; l < 8; ++l)
        r[l] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rows + l * row_step));
    const __m128i t0 = _mm_unpacklo_epi16(r[0], r[1]);
    const __m128i t1 = _mm_unpackhi_epi16(r[0], r[1]);
    const __m128i t2 = _mm_unpacklo_epi16(r[2], r[3]);
    const __m128i t3 = _mm_unpackhi_epi16(r[2], r[3]);
    const __m128i t4 = _mm_unpacklo_epi16(r[4], r[5]);
    const __m128i t5 = _mm_unpackhi_epi16(r[4], r[5]);
    const __m128i t6 = _mm_unpacklo_epi16(r[6], r[7]);
    const __m128i t7 = _mm_unpackhi_epi16(r[6], r[7]);
    const __m128i u0 = _mm_unpacklo_epi32(t0, t2);
    const __m128i u1 = _mm_unpackhi_epi32(t0, t2);
    const __m128i u2 = _mm_unpacklo_epi32(t1, t3);
    const __m128i u3 = _mm_unpackhi_epi32(t1, t3);
    const __m128i u4 = _mm_unpacklo_epi32(t4, t6);
    const __m128i u5 = _mm_unpackhi_epi32(t4, t6);
    const __m128i u6 = _mm_unpacklo_epi32(t5, t7);
    const __m128i u7 = _mm_unpackhi_epi32(t5, t7);
    const __m128i o[8] = {_mm_unpacklo_epi64(u0, u4), _mm_unpackhi_epi64(u0, u4),
                          _mm_unpacklo_epi64(u1, u5), _mm_unpackhi_epi64(u1, u5),
                          _mm_unpacklo_epi64(u2, u6), _mm_unpackhi_epi64(u2, u6),
                          _mm_unpacklo_epi64(u3, u7), _mm_unpackhi_epi64(u3, u7)};
    for (int j = 0; j < 8; ++j)
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + j * stride), o[j]);
}

// std::lround for a disparity d >= 0 (below 2^23), without the libm call: the fraction
// d - trunc(d) is exact in float, and halves round away from zero as lround does.
inline int round_half_away(float d) {
    const int t = static_cast<int>(d);
    return t + (d - static_cast<float>(t) >= 0.5f ? 1 : 0);
}

// parabola_offset for 15-bit costs, bit for bit: the numerator (|.| < 2^15) and the
// denominator (< 2^18) are exact in float, so the float division is the correctly rounded
// quotient; parabola_offset rounds it to double and then to float, which gives the same float
// because a quotient of such integers is never within half a double ulp (2^-53 relative) of a
// float rounding midpoint (2^-43 relative at the least) without being one. Single-precision
// division has about half the latency.
inline float parabola_offset_15bit(int c_minus, int c0, int c_plus) {
    const int denom = c_minus - 2 * c0 + c_plus;
    if (denom <= 0 || c_minus < c0 || c_plus < c0)
        return 0.0f;
    return static_cast<float>(c_minus - c_plus) / static_cast<float>(2 * denom);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define DM642_MATCH_AVX2 1
// The selection of 16 pixels at once with AVX2, on CPUs that have it (chosen at run time by
// use_avx2; the build itself targets plain SSE2). It reads the same disparity-major table as
// the 8-lane path (16 adjacent columns are one 256-bit load) and takes exactly its decisions,
// lane by lane: range, minimum, first index holding it, uniqueness count, neighbours, the
// single-precision parabola (test: both paths give identical maps).
struct View16 {
    const int16_t* base;  // table entry of lane 0 at disparity index 0
    ptrdiff_t step;       // from one disparity index to the next
    int x0;               // first column of the 16
    bool right_view;
    const uint8_t* active;  // column x searches when active[x] != 0
    float* out;             // output row
};

struct Geometry16 {
    int w, r, xs0, xs1, nd, min_d, max_d, uniqueness_pct;
    bool subpixel;
};

// POPCNT with AVX2: the lane counts use __builtin_popcount, which without it is a libgcc call
// (__popcountdi2, ~0.8% of a pipeline call's instructions). Every AVX2 CPU has POPCNT;
// use_avx2() checks both anyway.
#define DM642_AVX2 __attribute__((target("avx2,popcnt")))
DM642_AVX2 inline __m256i set16(int value) {
    return _mm256_set1_epi16(static_cast<int16_t>(value));
}
DM642_AVX2 inline __m256i load16(const int16_t* q) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
}
DM642_AVX2 inline __m256i blend16(__m256i mask, __m256i a, __m256i b) {  // mask ? a : b
    return _mm256_or_si256(_mm256_and_si256(mask, a), _mm256_andnot_si256(mask, b));
}
// Lanes 0..7 / 8..15 of 16 int16 as 8 int32 (sign-extended).
DM642_AVX2 inline __m256i lo32(__m256i x) {
    return _mm256_cvtepi16_epi32(_mm256_castsi256_si128(x));
}
DM642_AVX2 inline __m256i hi32(__m256i x) {
    return _mm256_cvtepi16_epi32(_mm256_extracti128_si256(x, 1));
}
// floor(p / 100) of 8 int32 lanes 0 <= p < 2^31, in order: exact, as in select8.
DM642_AVX2 inline __m256i div100(__m256i prod) {
    const __m256d hundred = _mm256_set1_pd(100.0);
    const __m128i a = _mm256_cvttpd_epi32(
        _mm256_div_pd(_mm256_cvtepi32_pd(_mm256_castsi256_si128(prod)), hundred));
    const __m128i b = _mm256_cvttpd_epi32(
        _mm256_div_pd(_mm256_cvtepi32_pd(_mm256_extracti128_si256(prod, 1)), hundred));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1);
}

DM642_AVX2 void select_view16(const View16& v, const Geometry16& g, MatchStats& st) {
    const __m256i zero = _mm256_setzero_si256();
    const __m256i ones = _mm256_cmpeq_epi16(zero, zero);
    const __m256i one = _mm256_set1_epi16(1);
    const __m256i big = _mm256_set1_epi16(std::numeric_limits<int16_t>::max());
    const __m256i xv = _mm256_add_epi16(
        set16(v.x0), _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    const __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi16(xv, set16(g.xs0 - 1)),
                                            _mm256_cmpgt_epi16(set16(g.xs1 + 1), xv));
    const __m256i idle = _mm256_cmpeq_epi16(
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v.active + v.x0))),
        zero);
    const __m256i reach = v.right_view ? _mm256_sub_epi16(set16(g.w - 1 - g.r), xv)
                                       : _mm256_sub_epi16(xv, set16(g.r));
    const __m256i n = _mm256_sub_epi16(_mm256_min_epi16(set16(g.max_d), reach), set16(g.min_d - 1));
    const __m256i valid =
        _mm256_andnot_si256(idle, _mm256_and_si256(inside, _mm256_cmpgt_epi16(n, zero)));
    if (_mm256_movemask_epi8(valid) == 0)
        return;
    const __m256i last = _mm256_sub_epi16(n, one);
    // Invalid lanes: nd - 1 in kmaxv and 0 in the khi candidates, neutral for klo and khi.
    const __m256i kmaxv = blend16(valid, last, set16(g.nd - 1));
    const __m256i khiv = _mm256_and_si256(valid, last);
    __m128i lo = _mm_min_epi16(_mm256_castsi256_si128(kmaxv), _mm256_extracti128_si256(kmaxv, 1));
    __m128i hi = _mm_max_epi16(_mm256_castsi256_si128(khiv), _mm256_extracti128_si256(khiv, 1));
    lo = _mm_min_epi16(lo, _mm_shuffle_epi32(lo, _MM_SHUFFLE(1, 0, 3, 2)));
    hi = _mm_max_epi16(hi, _mm_shuffle_epi32(hi, _MM_SHUFFLE(1, 0, 3, 2)));
    lo = _mm_min_epi16(lo, _mm_shuffle_epi32(lo, _MM_SHUFFLE(2, 3, 0, 1)));
    hi = _mm_max_epi16(hi, _mm_shuffle_epi32(hi, _MM_SHUFFLE(2, 3, 0, 1)));
    lo = _mm_min_epi16(lo, _mm_shufflelo_epi16(_mm_shufflehi_epi16(lo, 0xB1), 0xB1));
    hi = _mm_max_epi16(hi, _mm_shufflelo_epi16(_mm_shufflehi_epi16(hi, 0xB1), 0xB1));
    const int klo = static_cast<int16_t>(_mm_cvtsi128_si32(lo));
    const int khi = static_cast<int16_t>(_mm_cvtsi128_si32(hi));

    // Pass 1: the minimum of each lane.
    const ptrdiff_t step = v.step;
    __m256i mn0 = big;
    __m256i mn1 = big;
    const int16_t* q = v.base;
    int k = 0;
    for (; k + 1 <= klo; k += 2, q += 2 * step) {
        mn0 = _mm256_min_epi16(mn0, load16(q));
        mn1 = _mm256_min_epi16(mn1, load16(q + step));
    }
    for (; k <= klo; ++k, q += step)
        mn0 = _mm256_min_epi16(mn0, load16(q));
    __m256i mn = _mm256_min_epi16(mn0, mn1);
    __m256i kv = set16(k);
    for (; k <= khi; ++k, q += step) {
        const __m256i invalid = _mm256_cmpgt_epi16(kv, kmaxv);
        mn = _mm256_min_epi16(mn, blend16(invalid, big, load16(q)));
        kv = _mm256_add_epi16(kv, one);
    }
    // The uniqueness limit min(floor(min * (100 + u) / 100), 32767), as the 8-lane path.
    const int u = std::max(0, g.uniqueness_pct);
    __m256i limv = big;
    if (g.uniqueness_pct > 0) {
        alignas(32) int16_t lims[16];
        if (u <= 60000) {
            const __m256i f = set16(100 + u);
            const __m256i plo = _mm256_mullo_epi16(mn, f);
            const __m256i phi = _mm256_mulhi_epu16(mn, f);
            // unpack and packs both work within 128-bit halves, so the lane order survives.
            limv = _mm256_packs_epi32(div100(_mm256_unpacklo_epi16(plo, phi)),
                                      div100(_mm256_unpackhi_epi16(plo, phi)));
        } else {
            alignas(32) int16_t mins[16];
            _mm256_store_si256(reinterpret_cast<__m256i*>(mins), mn);
            for (int l = 0; l < 16; ++l) {
                const int64_t limit = static_cast<int64_t>(mins[l]) * (100 + u) / 100;
                lims[l] = static_cast<int16_t>(std::min<int64_t>(limit, 32767));
            }
            limv = _mm256_load_si256(reinterpret_cast<const __m256i*>(lims));
        }
    }
    // Pass 2: first index holding the minimum, count above the limit (padding counts above).
    __m256i gt = zero;
    __m256i seen = zero;
    __m256i idx = zero;
    q = v.base;
    k = 0;
    for (; k <= klo; ++k, q += step) {
        const __m256i c = load16(q);
        gt = _mm256_sub_epi16(gt, _mm256_cmpgt_epi16(c, limv));
        seen = _mm256_or_si256(seen, _mm256_cmpeq_epi16(c, mn));
        idx = _mm256_sub_epi16(idx, _mm256_cmpeq_epi16(seen, zero));
    }
    kv = set16(k);
    for (; k <= khi; ++k, q += step) {
        const __m256i raw = load16(q);
        const __m256i invalid = _mm256_cmpgt_epi16(kv, kmaxv);
        gt = _mm256_sub_epi16(gt, _mm256_or_si256(_mm256_cmpgt_epi16(raw, limv), invalid));
        seen = _mm256_or_si256(seen, _mm256_andnot_si256(invalid, _mm256_cmpeq_epi16(raw, mn)));
        idx = _mm256_sub_epi16(idx, _mm256_cmpeq_epi16(seen, zero));
        kv = _mm256_add_epi16(kv, one);
    }
    // Neighbours of the minimum, indices clamped to 0..khi (rows read above in every lane);
    // the masks drop lanes whose neighbour is outside their own range.
    alignas(32) int16_t best_l[16];
    alignas(32) int16_t cm1[16];
    alignas(32) int16_t cp1[16];
    _mm256_store_si256(reinterpret_cast<__m256i*>(best_l), idx);
    for (int l = 0; l < 16; ++l) {
        const int b = best_l[l];
        const int km = b > 0 ? b - 1 : 0;
        const int kp = b < khi ? b + 1 : khi;
        cm1[l] = v.base[l + km * step];
        cp1[l] = v.base[l + kp * step];
    }
    const __m256i cm = _mm256_load_si256(reinterpret_cast<const __m256i*>(cm1));
    const __m256i cp = _mm256_load_si256(reinterpret_cast<const __m256i*>(cp1));
    const __m256i nv = _mm256_and_si256(valid, n);
    const __m256i has_m1 = _mm256_cmpgt_epi16(idx, zero);
    const __m256i has_p1 = _mm256_cmpgt_epi16(_mm256_sub_epi16(nv, one), idx);
    __m256i ok = valid;
    if (g.uniqueness_pct > 0) {
        __m256i close = _mm256_sub_epi16(set16(khi), gt);
        close = _mm256_add_epi16(
            close, _mm256_and_si256(has_m1, _mm256_xor_si256(_mm256_cmpgt_epi16(cm, limv), ones)));
        close = _mm256_add_epi16(
            close, _mm256_and_si256(has_p1, _mm256_xor_si256(_mm256_cmpgt_epi16(cp, limv), ones)));
        ok = _mm256_andnot_si256(_mm256_cmpgt_epi16(close, zero), valid);
    }
    // One bit per lane: movemask gives two bits per 16-bit lane.
    const unsigned valid_bits = static_cast<unsigned>(_mm256_movemask_epi8(valid));
    const unsigned ok_bits = static_cast<unsigned>(_mm256_movemask_epi8(ok));
    st.searches += __builtin_popcount(valid_bits) / 2;
    if (ok_bits == 0)
        return;
    st.matches += __builtin_popcount(ok_bits) / 2;
    const __m256i dmin = _mm256_set1_epi32(g.min_d);
    __m256 d[2] = {_mm256_cvtepi32_ps(_mm256_add_epi32(lo32(idx), dmin)),
                   _mm256_cvtepi32_ps(_mm256_add_epi32(hi32(idx), dmin))};
    if (g.subpixel) {
        // Where the fit does not apply the lane adds +0.0f, leaving d (>= 0) as it is.
        const __m256i fit = _mm256_and_si256(has_m1, has_p1);
        const __m256i fit32[2] = {lo32(fit), hi32(fit)};
        const __m256i cm32[2] = {lo32(cm), hi32(cm)};
        const __m256i cp32[2] = {lo32(cp), hi32(cp)};
        const __m256i m32[2] = {lo32(mn), hi32(mn)};
        for (int h = 0; h < 2; ++h) {
            const __m256i denom = _mm256_sub_epi32(_mm256_add_epi32(cm32[h], cp32[h]),
                                                   _mm256_add_epi32(m32[h], m32[h]));
            const __m256i strict =
                _mm256_andnot_si256(_mm256_or_si256(_mm256_cmpgt_epi32(m32[h], cm32[h]),
                                                    _mm256_cmpgt_epi32(m32[h], cp32[h])),
                                    _mm256_cmpgt_epi32(denom, _mm256_setzero_si256()));
            const __m256 offset =
                _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(cm32[h], cp32[h])),
                              _mm256_cvtepi32_ps(_mm256_add_epi32(denom, denom)));
            d[h] = _mm256_add_ps(
                d[h],
                _mm256_and_ps(_mm256_castsi256_ps(_mm256_and_si256(fit32[h], strict)), offset));
        }
    }
    const __m256i ok32[2] = {lo32(ok), hi32(ok)};
    for (int h = 0; h < 2; ++h) {
        float* o = v.out + v.x0 + 8 * h;
        _mm256_storeu_ps(o,
                         _mm256_blendv_ps(_mm256_loadu_ps(o), d[h], _mm256_castsi256_ps(ok32[h])));
    }
}

// One row of the sweep with AVX2: the column slide and the window slide of the SSE2 loop in
// match() with 16 (and 32) disparities per instruction; same integer sums, so the same table.
struct RowSweep {
    int16_t* colsum;
    int16_t* block;
    int16_t* vt;
    int dp;  // a multiple of 8
    ptrdiff_t vs;
    int w, r, xs0, xs1;
    int off0;  // padded-row offset of column 0 at disparity min (offset(x) = off0 - x)
    const uint8_t* p_in;
    const uint8_t* p_out;
    const uint8_t* a_in;
    const uint8_t* a_out;
    bool slide;
};

DM642_AVX2 inline __m128i absdiff8x16(__m128i a, __m128i b) {
    return _mm_or_si128(_mm_subs_epu8(a, b), _mm_subs_epu8(b, a));
}

DM642_AVX2 inline void slide_column_avx2(int16_t* __restrict cs, const uint8_t* __restrict bi,
                                         const uint8_t* __restrict bo, uint8_t ai, uint8_t ao,
                                         int dp) {
    const __m256i va = _mm256_set1_epi8(static_cast<char>(ai));
    const __m256i vo = _mm256_set1_epi8(static_cast<char>(ao));
    int k = 0;
    for (; k + 32 <= dp; k += 32) {
        const __m256i b1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bi + k));
        const __m256i b2 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bo + k));
        const __m256i d1 = _mm256_or_si256(_mm256_subs_epu8(va, b1), _mm256_subs_epu8(b1, va));
        const __m256i d2 = _mm256_or_si256(_mm256_subs_epu8(vo, b2), _mm256_subs_epu8(b2, vo));
        __m256i* c = reinterpret_cast<__m256i*>(cs + k);
        const __m256i c0 =
            _mm256_sub_epi16(_mm256_add_epi16(_mm256_loadu_si256(c),
                                              _mm256_cvtepu8_epi16(_mm256_castsi256_si128(d1))),
                             _mm256_cvtepu8_epi16(_mm256_castsi256_si128(d2)));
        const __m256i c1 = _mm256_sub_epi16(
            _mm256_add_epi16(_mm256_loadu_si256(c + 1),
                             _mm256_cvtepu8_epi16(_mm256_extracti128_si256(d1, 1))),
            _mm256_cvtepu8_epi16(_mm256_extracti128_si256(d2, 1)));
        _mm256_storeu_si256(c, c0);
        _mm256_storeu_si256(c + 1, c1);
    }
    const __m128i va16 = _mm256_castsi256_si128(va);
    const __m128i vo16 = _mm256_castsi256_si128(vo);
    for (; k + 16 <= dp; k += 16) {
        const __m128i d1 =
            absdiff8x16(va16, _mm_loadu_si128(reinterpret_cast<const __m128i*>(bi + k)));
        const __m128i d2 =
            absdiff8x16(vo16, _mm_loadu_si128(reinterpret_cast<const __m128i*>(bo + k)));
        __m256i* c = reinterpret_cast<__m256i*>(cs + k);
        _mm256_storeu_si256(
            c, _mm256_sub_epi16(_mm256_add_epi16(_mm256_loadu_si256(c), _mm256_cvtepu8_epi16(d1)),
                                _mm256_cvtepu8_epi16(d2)));
    }
    if (k < dp) {
        const __m128i d1 =
            absdiff8x16(va16, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(bi + k)));
        const __m128i d2 =
            absdiff8x16(vo16, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(bo + k)));
        __m128i* c = reinterpret_cast<__m128i*>(cs + k);
        _mm_storeu_si128(c, _mm_sub_epi16(_mm_add_epi16(_mm_loadu_si128(c), _mm_cvtepu8_epi16(d1)),
                                          _mm_cvtepu8_epi16(d2)));
    }
}

// wanted: the row has a pixel to search (else only the column sums move on).
DM642_AVX2 void sweep_row_avx2(const RowSweep& s, bool wanted) {
    const int dp = s.dp;
    auto slide_to = [&](int x) {
        if (s.slide) {
            slide_column_avx2(s.colsum + static_cast<size_t>(x) * dp, s.p_in + s.off0 - x,
                              s.p_out + s.off0 - x, s.a_in[x], s.a_out[x], dp);
        }
    };
    if (!wanted) {
        for (int x = 0; x < s.w; ++x)
            slide_to(x);
        return;
    }
    const int r = s.r;
    for (int x = 0; x <= s.xs0 + r; ++x)
        slide_to(x);
    auto flush = [&](int x) {  // block of x is complete
        const int x0 = x & ~7;
        for (int kb = 0; kb < dp; kb += 8)
            transpose8(s.block + kb, dp, s.vt + static_cast<size_t>(kb) * s.vs + x0, s.vs);
    };
    {
        int16_t* b0 = s.block + static_cast<size_t>(s.xs0 & 7) * dp;
        std::fill(b0, b0 + dp, int16_t{0});
        for (int x = s.xs0 - r; x <= s.xs0 + r; ++x) {
            const int16_t* cs = s.colsum + static_cast<size_t>(x) * dp;
            for (int k = 0; k < dp; ++k)
                b0[k] = static_cast<int16_t>(b0[k] + cs[k]);
        }
        if ((s.xs0 & 7) == 7 || s.xs0 == s.xs1)
            flush(s.xs0);
    }
    for (int x = s.xs0 + 1; x <= s.xs1; ++x) {
        slide_to(x + r);
        const int16_t* prev = s.block + static_cast<size_t>((x - 1) & 7) * dp;
        int16_t* box = s.block + static_cast<size_t>(x & 7) * dp;
        const int16_t* cs_in = s.colsum + static_cast<size_t>(x + r) * dp;
        const int16_t* cs_out = s.colsum + static_cast<size_t>(x - r - 1) * dp;
        int k = 0;
        for (; k + 16 <= dp; k += 16) {
            _mm256_storeu_si256(
                reinterpret_cast<__m256i*>(box + k),
                _mm256_sub_epi16(_mm256_add_epi16(load16(prev + k), load16(cs_in + k)),
                                 load16(cs_out + k)));
        }
        if (k < dp) {
            const __m128i v = _mm_sub_epi16(
                _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + k)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(cs_in + k))),
                _mm_loadu_si128(reinterpret_cast<const __m128i*>(cs_out + k)));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(box + k), v);
        }
        if ((x & 7) == 7 || x == s.xs1)
            flush(x);
    }
    for (int x = s.xs1 + r + 1; x < s.w; ++x)
        slide_to(x);
}

// AVX2 present and not switched off (set_match_vector_path).
std::atomic<int>& avx2_override() {
    static std::atomic<int> forced{-1};  // -1 = follow the CPU
    return forced;
}

bool use_avx2() {
    const int forced = avx2_override().load(std::memory_order_relaxed);
    static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
    return has && forced != 0;
}
#endif

struct Scratch {
    std::vector<uint8_t> padded;
    std::vector<int16_t> colsum;
    std::vector<int16_t> block;
    std::vector<int16_t> vt;
    std::vector<uint8_t> wanted;
    std::vector<uint8_t> all;
};

MatchStats match(const cv::Mat& ref, const cv::Mat& other, const cv::Mat& mask,
                 const MatchParams& p, cv::Mat& disparity, cv::Mat& right_disparity,
                 MatchStats& right_stats) {
    MatchStats stats;
    const int w = ref.cols;
    const int h = ref.rows;
    const int r = p.window / 2;
    if (w < p.window || h < p.window)
        return stats;
    const int nd = p.max_disparity - p.min_disparity + 1;
    const int dp = (nd + 7) / 8 * 8;
    const int lp = w + p.max_disparity + dp + 16;
    const int ring = p.window + 1;
    // Scratch kept per thread between calls (no fresh pages per frame); all of it is
    // re-initialised here.
    thread_local Scratch scratch;
    std::vector<uint8_t>& padded = scratch.padded;
    padded.assign(static_cast<size_t>(ring) * lp, 0);
    auto padded_row = [&](int y) { return padded.data() + static_cast<size_t>(y % ring) * lp; };
    auto load_row = [&](int y) {
        const uint8_t* src = other.ptr<uint8_t>(y);
        uint8_t* dst = padded_row(y);
        for (int j = 0; j < w; ++j)
            dst[j] = src[w - 1 - j];
    };
    // Reversed right row: the right pixel at disparity min + k for left column x is
    // row[w - 1 - x + min + k].
    auto offset = [&](int x) { return w - 1 - x + p.min_disparity; };

    std::vector<int16_t>& colsum = scratch.colsum;
    colsum.assign(static_cast<size_t>(w) * dp, 0);
    // Window sums of the current 8-column block, x-major (8 x dp).
    std::vector<int16_t>& block = scratch.block;
    block.assign(static_cast<size_t>(8) * dp, 0);
    // Disparity-major table of the row: vt[k * vs + x]; wide enough for the right view's
    // diagonal reads of padding lanes.
    const ptrdiff_t vs = (w + p.max_disparity + 16 + 7) / 8 * 8;
    std::vector<int16_t>& vt = scratch.vt;
    vt.assign(static_cast<size_t>(dp) * vs + 8, 0);
    std::vector<uint8_t>& wanted = scratch.wanted;
    wanted.assign(w + 16, 0);
    for (int row = 0; row < p.window; ++row) {
        const uint8_t* a = ref.ptr<uint8_t>(row);
        load_row(row);
        const uint8_t* prow = padded_row(row);
        for (int x = 0; x < w; ++x) {
            const uint8_t av = a[x];
            const uint8_t* b = prow + offset(x);
            int16_t* cs = colsum.data() + static_cast<size_t>(x) * dp;
            for (int k = 0; k < dp; ++k)
                cs[k] = static_cast<int16_t>(cs[k] + absdiff(av, b[k]));
        }
    }

    const int xs0 = r;          // first column with a window
    const int xs1 = w - 1 - r;  // last
    alignas(16) int16_t kmax[8];
    Lanes lanes;
    // The per-pixel decisions of 8 lanes after select8, vectorised: the same integer tests and
    // the same single-precision parabola as the scalar loop below (which handles the block
    // that ends past the row), so the results are bit-identical; out holds the block's 8
    // output pixels, and lanes that do not match keep their value.
    auto finish8 = [&](const int16_t* base, ptrdiff_t step, int khi, __m128i n16, float* out,
                       MatchStats& st) {
        const __m128i zero = _mm_setzero_si128();
        const __m128i ones = _mm_cmpeq_epi16(zero, zero);
        alignas(16) int16_t cm1[8];
        alignas(16) int16_t cp1[8];
        for (int l = 0; l < 8; ++l) {
            // Neighbour indices clamped to 0..khi, rows select8 read in every lane: the reads
            // stay inside the table, and the masks below drop the lanes whose neighbour is
            // outside their own range.
            const int b = lanes.idx[l];
            const int km = b > 0 ? b - 1 : 0;
            const int kp = b < khi ? b + 1 : khi;
            cm1[l] = base[l + km * step];
            cp1[l] = base[l + kp * step];
        }
        const __m128i best = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.idx));
        const __m128i m = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.min));
        const __m128i cm = _mm_load_si128(reinterpret_cast<const __m128i*>(cm1));
        const __m128i cp = _mm_load_si128(reinterpret_cast<const __m128i*>(cp1));
        const __m128i valid = _mm_cmpgt_epi16(n16, zero);
        const __m128i has_m1 = _mm_cmpgt_epi16(best, zero);
        const __m128i has_p1 = _mm_cmpgt_epi16(_mm_sub_epi16(n16, _mm_set1_epi16(1)), best);
        __m128i ok = valid;
        if (p.uniqueness_pct > 0) {
            const __m128i lim = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.lim));
            const __m128i gt = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.gt));
            // Costs <= lim among 0..n-1, less the minimum itself and its two neighbours (the
            // masks are -1 where a neighbour is close, so adding them subtracts 1).
            __m128i close = _mm_sub_epi16(_mm_set1_epi16(static_cast<int16_t>(khi)), gt);
            close = _mm_add_epi16(
                close, _mm_and_si128(has_m1, _mm_xor_si128(_mm_cmpgt_epi16(cm, lim), ones)));
            close = _mm_add_epi16(
                close, _mm_and_si128(has_p1, _mm_xor_si128(_mm_cmpgt_epi16(cp, lim), ones)));
            ok = _mm_andnot_si128(_mm_cmpgt_epi16(close, zero), valid);
        }
        const unsigned valid_bits =
            static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(valid, zero)));
        const unsigned ok_bits =
            static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(ok, zero)));
        st.searches += __builtin_popcount(valid_bits);
        if (ok_bits == 0)
            return;
        st.matches += __builtin_popcount(ok_bits);
        const __m128i dmin = _mm_set1_epi32(p.min_disparity);
        __m128 d[2] = {_mm_cvtepi32_ps(_mm_add_epi32(_mm_unpacklo_epi16(best, zero), dmin)),
                       _mm_cvtepi32_ps(_mm_add_epi32(_mm_unpackhi_epi16(best, zero), dmin))};
        if (p.subpixel) {
            // parabola_offset_15bit in 4 lanes at a time; where the fit does not apply the
            // lane adds +0.0f, which leaves d (>= 0) unchanged, as the scalar skip does.
            const __m128i fit = _mm_and_si128(has_m1, has_p1);
            const __m128i fit32[2] = {_mm_unpacklo_epi16(fit, fit), _mm_unpackhi_epi16(fit, fit)};
            const __m128i cm32[2] = {_mm_unpacklo_epi16(cm, zero), _mm_unpackhi_epi16(cm, zero)};
            const __m128i cp32[2] = {_mm_unpacklo_epi16(cp, zero), _mm_unpackhi_epi16(cp, zero)};
            const __m128i m32[2] = {_mm_unpacklo_epi16(m, zero), _mm_unpackhi_epi16(m, zero)};
            for (int h = 0; h < 2; ++h) {
                const __m128i denom =
                    _mm_sub_epi32(_mm_add_epi32(cm32[h], cp32[h]), _mm_add_epi32(m32[h], m32[h]));
                const __m128i strict =
                    _mm_andnot_si128(_mm_or_si128(_mm_cmpgt_epi32(m32[h], cm32[h]),
                                                  _mm_cmpgt_epi32(m32[h], cp32[h])),
                                     _mm_cmpgt_epi32(denom, _mm_setzero_si128()));
                const __m128 offset = _mm_div_ps(_mm_cvtepi32_ps(_mm_sub_epi32(cm32[h], cp32[h])),
                                                 _mm_cvtepi32_ps(_mm_add_epi32(denom, denom)));
                d[h] = _mm_add_ps(
                    d[h], _mm_and_ps(_mm_castsi128_ps(_mm_and_si128(fit32[h], strict)), offset));
            }
        }
        const __m128i ok32[2] = {_mm_unpacklo_epi16(ok, ok), _mm_unpackhi_epi16(ok, ok)};
        for (int h = 0; h < 2; ++h) {
            const __m128 keep = _mm_loadu_ps(out + 4 * h);
            const __m128 sel = _mm_castsi128_ps(ok32[h]);
            _mm_storeu_ps(out + 4 * h, _mm_or_ps(_mm_and_ps(sel, d[h]), _mm_andnot_ps(sel, keep)));
        }
    };
    // Selection over the 8-column block starting at x0 (a multiple of 8) for one view;
    // active(x) says whether lane x searches, n(x) its number of disparities.
    const __m128i lane16 = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
    // Lane set-up in 16-bit lanes needs every column index below 2^15.
    const bool vector_lanes = w < 16384;
    auto run_view = [&](int x0, bool right_view, const uint8_t* active, float* out,
                        MatchStats& st) {
        const int16_t* base = vt.data() + x0 + (right_view ? p.min_disparity : 0);
        const ptrdiff_t step = right_view ? vs + 1 : vs;
        if (vector_lanes && x0 + 8 <= w) {
            // range_count and the activity test of the scalar loop below, for 8 lanes.
            const __m128i zero = _mm_setzero_si128();
            const __m128i xv = _mm_add_epi16(_mm_set1_epi16(static_cast<int16_t>(x0)), lane16);
            const __m128i inside =
                _mm_and_si128(_mm_cmpgt_epi16(xv, _mm_set1_epi16(static_cast<int16_t>(xs0 - 1))),
                              _mm_cmpgt_epi16(_mm_set1_epi16(static_cast<int16_t>(xs1 + 1)), xv));
            const __m128i idle8 = _mm_cmpeq_epi8(
                _mm_loadl_epi64(reinterpret_cast<const __m128i*>(active + x0)), zero);
            const __m128i idle = _mm_unpacklo_epi8(idle8, idle8);
            const __m128i reach =
                right_view ? _mm_sub_epi16(_mm_set1_epi16(static_cast<int16_t>(w - 1 - r)), xv)
                           : _mm_sub_epi16(xv, _mm_set1_epi16(static_cast<int16_t>(r)));
            const __m128i n = _mm_sub_epi16(
                _mm_min_epi16(_mm_set1_epi16(static_cast<int16_t>(p.max_disparity)), reach),
                _mm_set1_epi16(static_cast<int16_t>(p.min_disparity - 1)));
            const __m128i valid =
                _mm_andnot_si128(idle, _mm_and_si128(inside, _mm_cmpgt_epi16(n, zero)));
            if (_mm_movemask_epi8(valid) == 0)
                return;
            const __m128i last = _mm_sub_epi16(n, _mm_set1_epi16(1));
            const __m128i kmaxv =
                _mm_or_si128(_mm_and_si128(valid, last),
                             _mm_andnot_si128(valid, _mm_set1_epi16(static_cast<int16_t>(nd - 1))));
            _mm_store_si128(reinterpret_cast<__m128i*>(kmax), kmaxv);
            // Invalid lanes hold nd - 1 in lo and 0 in hi: neutral for the scalar loop's klo
            // (starts at nd - 1) and khi (starts at 0).
            __m128i lo = kmaxv;
            __m128i hi = _mm_and_si128(valid, last);
            lo = _mm_min_epi16(lo, _mm_shuffle_epi32(lo, _MM_SHUFFLE(1, 0, 3, 2)));
            hi = _mm_max_epi16(hi, _mm_shuffle_epi32(hi, _MM_SHUFFLE(1, 0, 3, 2)));
            lo = _mm_min_epi16(lo, _mm_shuffle_epi32(lo, _MM_SHUFFLE(2, 3, 0, 1)));
            hi = _mm_max_epi16(hi, _mm_shuffle_epi32(hi, _MM_SHUFFLE(2, 3, 0, 1)));
            lo = _mm_min_epi16(lo, _mm_shufflelo_epi16(_mm_shufflehi_epi16(lo, 0xB1), 0xB1));
            hi = _mm_max_epi16(hi, _mm_shufflelo_epi16(_mm_shufflehi_epi16(hi, 0xB1), 0xB1));
            const int klo = static_cast<int16_t>(_mm_cvtsi128_si32(lo));
            const int khi = static_cast<int16_t>(_mm_cvtsi128_si32(hi));
            select8(base, step, klo, khi, kmax, p.uniqueness_pct, lanes);
            finish8(base, step, khi, _mm_and_si128(valid, n), out + x0, st);
            return;
        }
        int klo = nd - 1;
        int khi = 0;
        bool any = false;
        int lane_n[8];
        for (int l = 0; l < 8; ++l) {
            const int x = x0 + l;
            int n = 0;
            if (x >= xs0 && x <= xs1 && active[x] != 0) {
                n = range_count(x, w, r, p,
                                right_view ? MatchReference::kRight : MatchReference::kLeft);
            }
            lane_n[l] = n;
            if (n <= 0) {
                kmax[l] = static_cast<int16_t>(nd - 1);  // result unused
                continue;
            }
            any = true;
            kmax[l] = static_cast<int16_t>(n - 1);
            klo = std::min(klo, n - 1);
            khi = std::max(khi, n - 1);
        }
        if (!any)
            return;
        select8(base, step, klo, khi, kmax, p.uniqueness_pct, lanes);
        for (int l = 0; l < 8; ++l) {
            const int n = lane_n[l];  // 0 where the lane does not search
            if (n <= 0)
                continue;
            const int x = x0 + l;
            ++st.searches;
            const int best = lanes.idx[l];
            const int16_t m = lanes.min[l];
            auto cost = [&](int k) { return base[l + k * step]; };
            if (p.uniqueness_pct > 0) {
                const int16_t lim = lanes.lim[l];
                // Costs <= lim among 0..n-1, less the minimum itself and its two neighbours.
                int close = khi + 1 - lanes.gt[l] - 1;
                if (best > 0)
                    close -= cost(best - 1) <= lim ? 1 : 0;
                if (best < n - 1)
                    close -= cost(best + 1) <= lim ? 1 : 0;
                if (close > 0)
                    continue;
            }
            float d = static_cast<float>(p.min_disparity + best);
            if (p.subpixel && best > 0 && best < n - 1)
                d += parabola_offset_15bit(cost(best - 1), m, cost(best + 1));
            ++st.matches;
            out[x] = d;
        }
    };

    // Every block of a row for one view: 16 columns at a time where AVX2 runs, else 8.
#if defined(DM642_MATCH_AVX2)
    const bool avx2 = vector_lanes && use_avx2();
#else
    constexpr bool avx2 = false;
#endif
#if defined(DM642_MATCH_AVX2)
    const Geometry16 geometry{
        w, r, xs0, xs1, nd, p.min_disparity, p.max_disparity, p.uniqueness_pct, p.subpixel};
#endif
    auto run_row = [&](bool right_view, const uint8_t* active, float* row_out, MatchStats& st) {
        int x0 = xs0 & ~7;
        while (x0 <= xs1) {
#if defined(DM642_MATCH_AVX2)
            if (avx2 && (x0 & 15) == 0 && x0 + 16 <= w) {
                const View16 v{vt.data() + x0 + (right_view ? p.min_disparity : 0),
                               right_view ? vs + 1 : vs,
                               x0,
                               right_view,
                               active,
                               row_out};
                select_view16(v, geometry, st);
                x0 += 16;
                continue;
            }
#endif
            run_view(x0, right_view, active, row_out, st);
            x0 += 8;
        }
    };

    std::vector<uint8_t>& all = scratch.all;
    all.assign(w + 16, 1);
    for (int y = r; y < h - r; ++y) {
        const bool slide = y > r;
        const uint8_t* a_in = slide ? ref.ptr<uint8_t>(y + r) : nullptr;
        const uint8_t* a_out = slide ? ref.ptr<uint8_t>(y - r - 1) : nullptr;
        if (slide)
            load_row(y + r);
        const uint8_t* p_in = padded_row(y + r);
        const uint8_t* p_out = slide ? padded_row(y - r - 1) : nullptr;
        auto slide_to = [&](int x) {
            if (slide) {
                slide_column(colsum.data() + static_cast<size_t>(x) * dp, p_in + offset(x),
                             p_out + offset(x), a_in[x], a_out[x], dp);
            }
        };
        const uint8_t* m = mask.empty() ? all.data() : mask.ptr<uint8_t>(y);
        bool row_wanted = false;
        for (int x = xs0; x <= xs1 && !row_wanted; ++x)
            row_wanted = m[x] != 0;
#if defined(DM642_MATCH_AVX2)
        if (avx2) {
            const RowSweep sweep{
                colsum.data(),           block.data(), vt.data(), dp,   vs,    w,    r, xs0, xs1,
                w - 1 + p.min_disparity, p_in,         p_out,     a_in, a_out, slide};
            sweep_row_avx2(sweep, row_wanted);
        }
#endif
        if (!row_wanted) {
            if (!avx2) {
                for (int x = 0; x < w; ++x)
                    slide_to(x);
            }
            continue;
        }
        if (!avx2) {
            for (int x = 0; x <= xs0 + r; ++x)
                slide_to(x);
            auto flush = [&](int x) {  // block of x is complete
                const int x0 = x & ~7;
                for (int kb = 0; kb < dp; kb += 8)
                    transpose8(block.data() + kb, dp, vt.data() + static_cast<size_t>(kb) * vs + x0,
                               vs);
            };
            {
                int16_t* b0 = block.data() + static_cast<size_t>(xs0 & 7) * dp;
                std::fill(b0, b0 + dp, int16_t{0});
                for (int x = xs0 - r; x <= xs0 + r; ++x) {
                    const int16_t* cs = colsum.data() + static_cast<size_t>(x) * dp;
                    for (int k = 0; k < dp; ++k)
                        b0[k] = static_cast<int16_t>(b0[k] + cs[k]);
                }
                if ((xs0 & 7) == 7 || xs0 == xs1)
                    flush(xs0);
            }
            for (int x = xs0 + 1; x <= xs1; ++x) {
                slide_to(x + r);
                const int16_t* prev = block.data() + static_cast<size_t>((x - 1) & 7) * dp;
                int16_t* box = block.data() + static_cast<size_t>(x & 7) * dp;
                const int16_t* cs_in = colsum.data() + static_cast<size_t>(x + r) * dp;
                const int16_t* cs_out = colsum.data() + static_cast<size_t>(x - r - 1) * dp;
                for (int k = 0; k < dp; k += 8) {
                    const __m128i v = _mm_sub_epi16(
                        _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + k)),
                                      _mm_loadu_si128(reinterpret_cast<const __m128i*>(cs_in + k))),
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(cs_out + k)));
                    _mm_storeu_si128(reinterpret_cast<__m128i*>(box + k), v);
                }
                if ((x & 7) == 7 || x == xs1)
                    flush(x);
            }
            for (int x = xs1 + r + 1; x < w; ++x)
                slide_to(x);
        }

        float* out = disparity.ptr<float>(y);
        run_row(false, m, out, stats);
        // Right view where the left-right check will read (left_right_lookup_mask).
        std::fill(wanted.begin(), wanted.end(), uint8_t{0});
        bool any_right = false;
        for (int x = xs0; x <= xs1; ++x) {
            if (out[x] < 0)
                continue;
            const int xr = x - round_half_away(out[x]);
            if (xr >= 0 && xr < w) {
                wanted[xr] = 1;
                any_right = true;
            }
        }
        if (!any_right)
            continue;
        float* rout = right_disparity.ptr<float>(y);
        run_row(true, wanted.data(), rout, right_stats);
    }
    return stats;
}

}  // namespace both_sse2
#endif

// The narrowest sum type that holds every window SAD of these images: 15-bit sums run the
// signed SSE2 path, 16-bit the generic one, wider windows 32 bits.
enum class SumWidth { k15, k16, k32 };
SumWidth sum_width(const cv::Mat& a, const cv::Mat& b, int window) {
    double max_a = 0;
    double max_b = 0;
    cv::minMaxLoc(a, nullptr, &max_a);
    cv::minMaxLoc(b, nullptr, &max_b);
    // |a - b| <= max(a, b) for non-negative pixels.
    const int64_t max_sad =
        static_cast<int64_t>(window) * window * static_cast<int64_t>(std::max(max_a, max_b));
    if (max_sad <= std::numeric_limits<int16_t>::max())
        return SumWidth::k15;
    if (max_sad <= std::numeric_limits<uint16_t>::max())
        return SumWidth::k16;
    return SumWidth::k32;
}

template <typename... Args>
MatchStats match_dispatch(SumWidth width, Args&&... args) {
    switch (width) {
        case SumWidth::k15:
            return match_fast<int16_t>(std::forward<Args>(args)...);
        case SumWidth::k16:
            return match_fast<uint16_t>(std::forward<Args>(args)...);
        default:
            return match_fast<uint32_t>(std::forward<Args>(args)...);
    }
}

}  // namespace

void set_match_vector_path(MatchVectorPath path) {
#if defined(DM642_MATCH_AVX2)
    both_sse2::avx2_override().store(path == MatchVectorPath::kPortable ? 0 : -1,
                                     std::memory_order_relaxed);
#else
    (void)path;
#endif
}

const char* match_vector_path() {
#if defined(DM642_MATCH_AVX2)
    if (both_sse2::use_avx2())
        return "avx2";
#endif
#if defined(__SSE2__)
    return "sse2";
#else
    return "generic";
#endif
}

float parabola_offset(int32_t c_minus, int32_t c0, int32_t c_plus) {
    const int64_t denom = static_cast<int64_t>(c_minus) - 2 * static_cast<int64_t>(c0) + c_plus;
    if (denom <= 0 || c_minus < c0 || c_plus < c0)
        return 0.0f;
    return static_cast<float>(static_cast<double>(c_minus - c_plus) / (2.0 * denom));
}

MatchStats match_sad(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                     const MatchParams& params, MatchReference reference, cv::Mat& disparity,
                     cv::Mat* min_cost) {
    check_inputs(left, right, mask, params);
    const cv::Mat& ref = reference == MatchReference::kLeft ? left : right;
    const cv::Mat& other = reference == MatchReference::kLeft ? right : left;
    init_outputs(ref, disparity, min_cost);
    return match_dispatch(sum_width(left, right, params.window), ref, other, mask, params,
                          reference, disparity, min_cost, nullptr, nullptr);
}

MatchStats match_sad_both(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                          const MatchParams& params, cv::Mat& left_disparity,
                          cv::Mat& right_disparity, MatchStats* right_stats) {
    check_inputs(left, right, mask, params);
    init_outputs(left, left_disparity, nullptr);
    init_outputs(right, right_disparity, nullptr);
    MatchStats local;
    MatchStats* rs = right_stats != nullptr ? right_stats : &local;
    *rs = MatchStats{};
    const SumWidth width = sum_width(left, right, params.window);
#if defined(__SSE2__)
    if (width == SumWidth::k15 && params.max_disparity - params.min_disparity < 4096) {
        return both_sse2::match(left, right, mask, params, left_disparity, right_disparity, *rs);
    }
#endif
    return match_dispatch(width, left, right, mask, params, MatchReference::kLeft, left_disparity,
                          nullptr, &right_disparity, rs);
}

MatchStats match_sad_reference(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                               const MatchParams& params, MatchReference reference,
                               cv::Mat& disparity, cv::Mat* min_cost) {
    check_inputs(left, right, mask, params);
    const bool left_ref = reference == MatchReference::kLeft;
    const cv::Mat& ref = left_ref ? left : right;
    const cv::Mat& other = left_ref ? right : left;
    init_outputs(ref, disparity, min_cost);
    MatchStats stats;
    const int w = ref.cols;
    const int h = ref.rows;
    const int r = params.window / 2;
    std::vector<int32_t> costs(params.max_disparity - params.min_disparity + 1);
    for (int y = r; y < h - r; ++y) {
        for (int x = r; x < w - r; ++x) {
            if (!mask.empty() && mask.at<uint8_t>(y, x) == 0)
                continue;
            const int n = range_count(x, w, r, params, reference);
            if (n <= 0)
                continue;
            ++stats.searches;
            for (int k = 0; k < n; ++k) {
                const int d = params.min_disparity + k;
                const int xo = left_ref ? x - d : x + d;
                int32_t sum = 0;
                for (int dy = -r; dy <= r; ++dy) {
                    const uint8_t* a = ref.ptr<uint8_t>(y + dy);
                    const uint8_t* b = other.ptr<uint8_t>(y + dy);
                    for (int dx = -r; dx <= r; ++dx) {
                        sum += std::abs(static_cast<int>(a[x + dx]) - b[xo + dx]);
                    }
                }
                costs[k] = sum;
            }
            float d = 0;
            int32_t c = 0;
            if (choose_disparity(costs.data(), n, params, d, c)) {
                ++stats.matches;
                disparity.at<float>(y, x) = d;
                if (min_cost != nullptr)
                    min_cost->at<int32_t>(y, x) = c;
            }
        }
    }
    return stats;
}

void prefilter_xsobel(const cv::Mat& src, int cap, cv::Mat& dst) {
    if (src.empty() || src.type() != CV_8UC1) {
        throw_input_error("", "prefilter", "expected a non-empty CV_8UC1 image");
    }
    if (cap < 1 || cap > 127) {
        throw_input_error("", "algo.prefilter_cap", std::to_string(cap) + " is outside 1..127");
    }
    const int w = src.cols;
    const int h = src.rows;
    dst.create(src.size(), CV_8UC1);
    // BORDER_REFLECT_101 index, defined for images at least 2 pixels wide/high.
    auto reflect = [](int i, int n) {
        if (n == 1)
            return 0;
        if (i < 0)
            return -i;
        if (i >= n)
            return 2 * n - 2 - i;
        return i;
    };
    std::vector<int16_t> gx(w);
    for (int y = 0; y < h; ++y) {
        const uint8_t* up = src.ptr<uint8_t>(reflect(y - 1, h));
        const uint8_t* mid = src.ptr<uint8_t>(y);
        const uint8_t* dn = src.ptr<uint8_t>(reflect(y + 1, h));
        auto at = [&](int x) {
            const int xl = reflect(x - 1, w);
            const int xr = reflect(x + 1, w);
            return static_cast<int16_t>((up[xr] - up[xl]) + 2 * (mid[xr] - mid[xl]) +
                                        (dn[xr] - dn[xl]));
        };
        gx[0] = at(0);
        for (int x = 1; x < w - 1; ++x) {
            gx[x] = static_cast<int16_t>((up[x + 1] - up[x - 1]) + 2 * (mid[x + 1] - mid[x - 1]) +
                                         (dn[x + 1] - dn[x - 1]));
        }
        if (w > 1)
            gx[w - 1] = at(w - 1);
        uint8_t* out = dst.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x) {
            const int v = std::min<int>(std::max<int>(gx[x], -cap), cap) + cap;
            out[x] = static_cast<uint8_t>(v);
        }
    }
}

}  // namespace dm642
