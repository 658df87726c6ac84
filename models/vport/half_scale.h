// The video port's 1/2 horizontal scaler (SPRU629 input filter, dm642-facts.md 5, S12 p.88):
// Y'[j] = (-3 Y[2j-2] + 32 Y[2j-1] + 70 Y[2j] + 32 Y[2j+1] - 3 Y[2j+2]) / 128, so output j is
// centred on input 2j. Plain C++ (no SystemC) so it can be tested against a direct filter.
//
// Edge handling (assumption, not found in the sources): indices outside the line repeat the
// nearest edge sample. Rounding (assumption): add 64, then floor-divide by 128, then clamp
// to 0..255. Chroma (assumption): Cb and Cr lines (360 samples each) go through the same
// 5-tap filter and decimation, giving 180 samples each, so 4:2:2 is preserved.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dm642 {

constexpr int kHalfScaleTaps[5] = {-3, 32, 70, 32, -3};

// Writes n_in / 2 outputs; n_in may be any size >= 0.
void half_scale_line(const uint8_t* in, size_t n_in, uint8_t* out);

// The interior runs 16 outputs per AVX2 step where the CPU has AVX2 (chosen at run time; the
// build targets SSE2), else 8 per SSE2 step; the outputs are the same. kPortable forces the
// SSE2 path, for tests comparing the two.
enum class HalfScalePath { kAuto, kPortable };
void set_half_scale_path(HalfScalePath path);

}  // namespace dm642
