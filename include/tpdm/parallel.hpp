// Thread count of the library's parallel loops (OpenMP and Embree's build).
// Results never depend on it.
#pragma once

#include <functional>

namespace tpdm {

// n <= 0 means: all hardware threads.
void set_thread_count(int n);
int thread_count();

// Runs a and b at the same time (b on a thread of its own) when more than one
// thread is allowed, else one after the other; then rethrows a's exception,
// or else b's, as if they had run in turn.
void run_both(const std::function<void()>& a, const std::function<void()>& b);

}  // namespace tpdm
