// Thread count of the library's parallel loops (OpenMP and Embree's build).
// Results never depend on it.
#pragma once

namespace tpdm {

// n <= 0 means: all hardware threads.
void set_thread_count(int n);
int thread_count();

}  // namespace tpdm
