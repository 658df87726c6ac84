#include "models/vport/half_scale.h"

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

}  // namespace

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
    long interior_end = j;
    while (interior_end < n_out && 2 * interior_end + 2 <= last)
        ++interior_end;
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
