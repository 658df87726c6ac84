// TI IMGLIB reference kernels described as loop nests for the C64x cost model, and the check
// of the model's predictions against the cycle formulas TI publishes in the kernels' headers
// (dm642-facts.md 9). Each description follows what the kernel's header (TECHNIQUES, NOTES) and,
// for IMG_sad_16x16, TI's scheduled assembly say about its loop structure; the constant terms
// come from the pipeline prologue/epilogue, the setup chain and the call overhead, never from a
// fitted constant. docs/models/c64x.md explains every description.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "models/c64x/cost_model.h"

namespace dm642 {

KernelDesc img_sad_16x16();
KernelDesc img_mad_8x8(int sx, int sy);
KernelDesc img_mad_16x16(int h, int v);
KernelDesc img_pix_expand(int n);
KernelDesc img_pix_sat(int n);
KernelDesc img_sobel_3x3_16(int cols, int rows);
KernelDesc img_corr_3x3_i16_c16s(int n_out);
KernelDesc img_conv_3x3_i16_c16s(int x_dim);

struct ValidationRow {
    std::string kernel;
    std::string size;       // e.g. "sx=64 sy=32"
    std::string formula;    // the published formula, verbatim
    std::string source;     // header it comes from
    int64_t published = 0;  // the formula's value at this size
    int64_t predicted = 0;  // the model's CPU cycles (published numbers assume no cache stalls)
    double rel_error = 0;   // (predicted - published) / published
};

// The validation table: every reference kernel at the sizes its header quotes plus half and
// double the first quoted size (the rule is fixed here, not chosen per kernel).
std::vector<ValidationRow> imglib_validation(const CostParams& params);

// The tolerance `dm642tb costmodel --validate` enforces.
constexpr double kValidationTolerance = 0.10;

}  // namespace dm642
