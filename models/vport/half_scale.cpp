#include "models/vport/half_scale.h"

namespace dm642 {

void half_scale_line(const uint8_t* in, size_t n_in, uint8_t* out) {
    const size_t n_out = n_in / 2;
    const long last = static_cast<long>(n_in) - 1;
    for (size_t j = 0; j < n_out; ++j) {
        const long centre = 2 * static_cast<long>(j);
        int sum = 64;
        for (int t = 0; t < 5; ++t) {
            long k = centre + t - 2;
            k = k < 0 ? 0 : (k > last ? last : k);
            sum += kHalfScaleTaps[t] * in[k];
        }
        // The sum of the taps is 128; negative sums (overshoot) clamp to 0.
        int v = sum < 0 ? 0 : sum / 128;
        out[j] = static_cast<uint8_t>(v > 255 ? 255 : v);
    }
}

}  // namespace dm642
