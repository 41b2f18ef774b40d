#include "tpdm/parallel.hpp"

#include <omp.h>

namespace tpdm {

void set_thread_count(int n) { omp_set_num_threads(n > 0 ? n : omp_get_num_procs()); }

int thread_count() { return omp_get_max_threads(); }

}  // namespace tpdm
