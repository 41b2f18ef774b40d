// exp(-x) for x >= 0 over an array, in vector registers (GCC/Clang vector
// extensions): four lanes with AVX2 where the processor has it, else two.
// Every path does the same IEEE operations per lane (no fused multiply-add),
// so the results are the same bits on every x86-64 processor. Within 3 ulp
// of std::exp; below exp(-708) it gives 0. MSDM2's Gaussian weights are most
// of its arithmetic (docs/metrics.md, MSDM2).
#pragma once

#include <cstddef>

namespace tpdm::detail {

// x[i] = exp(-x[i]) for i < n.
void exp_negative(double* x, std::size_t n);

}  // namespace tpdm::detail
