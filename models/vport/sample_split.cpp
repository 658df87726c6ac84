#include "models/vport/sample_split.h"

#include "models/core/avx2_dispatch.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DM642_SPLIT_AVX2 1
#endif

namespace dm642 {

namespace {

void split_portable(const uint8_t* active, size_t from, size_t groups, uint8_t* y, uint8_t* cb,
                    uint8_t* cr) {
    for (size_t pair = from; pair < groups; ++pair) {
        const uint8_t* g = active + 4 * pair;
        cb[pair] = g[0];
        y[2 * pair] = g[1];
        cr[pair] = g[2];
        y[2 * pair + 1] = g[3];
    }
}

#if defined(DM642_SPLIT_AVX2)
Avx2Dispatch& dispatch() {
    static Avx2Dispatch d;
    return d;
}

// Eight groups (32 bytes) per step. The byte shuffle works inside each 128-bit half, so each
// half becomes its four groups' Y (8 bytes), Cb (4) and Cr (4); a quadword permute then puts
// both halves' Y together (16 bytes) and their Cb, Cr dwords after them. Returns the first
// group it did not split.
__attribute__((target("avx2"))) size_t split_avx2(const uint8_t* active, size_t groups, uint8_t* y,
                                                  uint8_t* cb, uint8_t* cr) {
    const __m256i order = _mm256_setr_epi8(1, 3, 5, 7, 9, 11, 13, 15, 0, 4, 8, 12, 2, 6, 10, 14, 1,
                                           3, 5, 7, 9, 11, 13, 15, 0, 4, 8, 12, 2, 6, 10, 14);
    size_t g = 0;
    for (; g + 8 <= groups; g += 8) {
        const __m256i in = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(active + 4 * g));
        // [Y0-7 | Cb0-3 Cr0-3 | Y8-15 | Cb4-7 Cr4-7] by quadword -> [Y0-7 Y8-15 | Cb Cr Cb Cr]
        const __m256i lanes = _mm256_permute4x64_epi64(_mm256_shuffle_epi8(in, order), 0xD8);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(y + 2 * g), _mm256_castsi256_si128(lanes));
        // dwords [Cb0-3, Cr0-3, Cb4-7, Cr4-7] -> [Cb0-3, Cb4-7, Cr0-3, Cr4-7]
        const __m128i chroma = _mm_shuffle_epi32(_mm256_extracti128_si256(lanes, 1), 0xD8);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cb + g), chroma);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cr + g), _mm_srli_si128(chroma, 8));
    }
    return g;
}
#endif

}  // namespace

void set_split_path(SplitPath path) {
#if defined(DM642_SPLIT_AVX2)
    dispatch().force_portable(path == SplitPath::kPortable);
#else
    (void)path;
#endif
}

void split_cbycry(const uint8_t* active, size_t groups, uint8_t* y, uint8_t* cb, uint8_t* cr) {
    size_t done = 0;
#if defined(DM642_SPLIT_AVX2)
    if (dispatch().use_avx2())
        done = split_avx2(active, groups, y, cb, cr);
#endif
    split_portable(active, done, groups, y, cb, cr);
}

}  // namespace dm642
