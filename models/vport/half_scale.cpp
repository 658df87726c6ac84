#include "models/vport/half_scale.h"

#include <algorithm>

#include "models/core/avx2_dispatch.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DM642_HALF_SCALE_AVX2 1
#endif

namespace dm642 {

namespace {

// Rounding and clamping of half_scale.h: add 64, floor-divide by 128, clamp to 0..255.
inline uint8_t finish(int sum) {
    const int v = sum < 0 ? 0 : sum / 128;
    return static_cast<uint8_t>(v > 255 ? 255 : v);
}

// Output j with the edge rule: indices outside the line repeat the nearest sample.
uint8_t clamped_output(const uint8_t* in, long last, long j) {
    const long centre = 2 * j;
    int sum = 64;
    for (int t = 0; t < 5; ++t) {
        long k = centre + t - 2;
        k = k < 0 ? 0 : (k > last ? last : k);
        sum += kHalfScaleTaps[t] * in[k];
    }
    return finish(sum);
}

#if defined(DM642_HALF_SCALE_AVX2)
Avx2Dispatch& dispatch() {
    static Avx2Dispatch d;
    return d;
}

// The SSE2 step below on 256-bit registers: sixteen outputs, lanes 0..7 in the low half and
// 8..15 in the high half (16-bit lane arithmetic never crosses the halves), so only the final
// pack needs the halves put back in order. Runs while the 32-byte load at input 2j + 2 stays
// inside the line; returns the first output it did not write.
__attribute__((target("avx2"))) long interior_avx2(const uint8_t* in, long j, long interior_end,
                                                   long last, uint8_t* out) {
    const __m256i low_byte = _mm256_set1_epi16(0x00FF);
    const __m256i tap_side = _mm256_set1_epi16(static_cast<short>(kHalfScaleTaps[1]));
    const __m256i tap_centre = _mm256_set1_epi16(static_cast<short>(kHalfScaleTaps[2]));
    const __m256i tap_outer = _mm256_set1_epi16(static_cast<short>(-kHalfScaleTaps[0]));
    const __m256i rounding = _mm256_set1_epi16(64);
    for (; j + 16 <= interior_end && 2 * j + 33 <= last; j += 16) {
        const __m256i before = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 2 * j - 2));
        const __m256i centre = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 2 * j));
        const __m256i after = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 2 * j + 2));
        const __m256i e0 = _mm256_and_si256(before, low_byte);
        const __m256i o0 = _mm256_srli_epi16(before, 8);
        const __m256i e1 = _mm256_and_si256(centre, low_byte);
        const __m256i o1 = _mm256_srli_epi16(centre, 8);
        const __m256i e2 = _mm256_and_si256(after, low_byte);
        const __m256i positive = _mm256_add_epi16(
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(o0, o1), tap_side),
                             _mm256_mullo_epi16(e1, tap_centre)),
            rounding);
        const __m256i negative = _mm256_mullo_epi16(_mm256_add_epi16(e0, e2), tap_outer);
        const __m256i v = _mm256_srli_epi16(_mm256_subs_epu16(positive, negative), 7);
        // packus per half gives [lo8 lo8 | hi8 hi8]; quadwords 0 and 2 are the sixteen bytes.
        const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(v, v), 0x08);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + j), _mm256_castsi256_si128(packed));
    }
    return j;
}
#endif

}  // namespace

void set_half_scale_path(HalfScalePath path) {
#if defined(DM642_HALF_SCALE_AVX2)
    dispatch().force_portable(path == HalfScalePath::kPortable);
#else
    (void)path;
#endif
}

void half_scale_line(const uint8_t* in, size_t n_in, uint8_t* out) {
    const long n_out = static_cast<long>(n_in / 2);
    const long last = static_cast<long>(n_in) - 1;
    // Outputs whose five taps all lie inside the line need no clamping; this loop runs once
    // per captured line per component, so it is kept free of per-tap branches.
    long j = 0;
    for (; j < n_out && 2 * j - 2 < 0; ++j)
        out[j] = clamped_output(in, last, j);
    // Interior: the same sum, written so the compiler can vectorise it (max/shift/min equal
    // finish() for every int: a non-negative sum / 128 is sum >> 7).
    // The first output whose last tap 2j + 2 passes the end of the line.
    const long past_interior = last >= 2 ? (last - 2) / 2 + 1 : 0;
    const long interior_end = std::max(j, std::min(n_out, past_interior));
#if defined(DM642_HALF_SCALE_AVX2)
    if (dispatch().use_avx2())
        j = interior_avx2(in, j, interior_end, last, out);
#endif
#if defined(__SSE2__)
    // Eight outputs at a time, exact: a 16-byte load at input 2k-2 holds, per 16-bit lane i,
    // the even sample Y[2(k+i)-2] in its low byte and the odd one Y[2(k+i)-1] in its high
    // byte. The positive taps and the rounding term stay below 2^16 (34 234 at most), the
    // negative ones are subtracted with unsigned saturation, which is the clamp at 0, and
    // the pack to bytes is the clamp at 255.
    const __m128i low_byte = _mm_set1_epi16(0x00FF);
    const __m128i tap_side = _mm_set1_epi16(static_cast<short>(kHalfScaleTaps[1]));
    const __m128i tap_centre = _mm_set1_epi16(static_cast<short>(kHalfScaleTaps[2]));
    const __m128i tap_outer = _mm_set1_epi16(static_cast<short>(-kHalfScaleTaps[0]));
    const __m128i rounding = _mm_set1_epi16(64);
    static_assert(kHalfScaleTaps[0] == kHalfScaleTaps[4] &&
                      kHalfScaleTaps[1] == kHalfScaleTaps[3] && kHalfScaleTaps[0] < 0 &&
                      kHalfScaleTaps[1] > 0 && kHalfScaleTaps[2] > 0,
                  "the vector path assumes symmetric taps, negative outside");
    for (; j + 8 <= interior_end && 2 * j + 17 <= last; j += 8) {
        const __m128i before = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * j - 2));
        const __m128i centre = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * j));
        const __m128i after = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * j + 2));
        const __m128i e0 = _mm_and_si128(before, low_byte);
        const __m128i o0 = _mm_srli_epi16(before, 8);
        const __m128i e1 = _mm_and_si128(centre, low_byte);
        const __m128i o1 = _mm_srli_epi16(centre, 8);
        const __m128i e2 = _mm_and_si128(after, low_byte);
        const __m128i positive =
            _mm_add_epi16(_mm_add_epi16(_mm_mullo_epi16(_mm_add_epi16(o0, o1), tap_side),
                                        _mm_mullo_epi16(e1, tap_centre)),
                          rounding);
        const __m128i negative = _mm_mullo_epi16(_mm_add_epi16(e0, e2), tap_outer);
        const __m128i v = _mm_srli_epi16(_mm_subs_epu16(positive, negative), 7);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + j), _mm_packus_epi16(v, v));
    }
#endif
    for (; j < interior_end; ++j) {
        const uint8_t* p = in + 2 * j - 2;
        const int sum = 64 + kHalfScaleTaps[0] * p[0] + kHalfScaleTaps[1] * p[1] +
                        kHalfScaleTaps[2] * p[2] + kHalfScaleTaps[3] * p[3] +
                        kHalfScaleTaps[4] * p[4];
        const int v = (sum < 0 ? 0 : sum) >> 7;
        out[j] = static_cast<uint8_t>(v > 255 ? 255 : v);
    }
    for (; j < n_out; ++j)
        out[j] = clamped_output(in, last, j);
}

}  // namespace dm642
