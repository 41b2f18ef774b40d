// exp(-x) for x >= 0 over an array, in vector registers (GCC/Clang vector
// extensions): eight lanes with AVX-512, four with AVX2 where the processor
// has them, else two.
// Every path does the same IEEE operations per lane (no fused multiply-add),
// so the results are the same bits on every x86-64 processor. Within 3 ulp
// of std::exp; below exp(-708) it gives 0. MSDM2's Gaussian weights are most
// of its arithmetic (docs/metrics.md, MSDM2).
#pragma once

#include <cstddef>

namespace tpdm::detail {

// x[i] = exp(-x[i]) for i < n.
void exp_negative(double* x, std::size_t n);

// The lanes exp_negative uses on this processor (8, 4 or 2), and the same in
// at most `width` lanes (for the tests: every width gives the same bits).
int exp_negative_lanes();
void exp_negative(double* x, std::size_t n, int width);

}  // namespace tpdm::detail
