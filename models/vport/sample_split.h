// The video port's demultiplexer for BT.656 active video: Cb Y Cr Y groups into separate Y,
// Cb and Cr lines (dm642-facts.md 5). Plain C++ (no SystemC) so it can be tested on its own.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dm642 {

// Splits `groups` whole Cb Y Cr Y groups of `active` into y (2 per group), cb and cr (1 each).
void split_cbycry(const uint8_t* active, size_t groups, uint8_t* y, uint8_t* cb, uint8_t* cr);

// Eight groups per AVX2 step where the CPU has AVX2 (chosen at run time; the build targets
// SSE2), else the compiler's own vectorisation of the byte loop; the outputs are the same.
// kPortable forces the byte loop, for tests comparing the two.
enum class SplitPath { kAuto, kPortable };
void set_split_path(SplitPath path);

}  // namespace dm642
