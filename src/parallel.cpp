#include "tpdm/parallel.hpp"

#include <omp.h>

#include <exception>
#include <thread>

namespace tpdm {

void set_thread_count(int n) { omp_set_num_threads(n > 0 ? n : omp_get_num_procs()); }

int thread_count() { return omp_get_max_threads(); }

void run_both(const std::function<void()>& a, const std::function<void()>& b) {
  if (thread_count() < 2) {
    a();
    b();
    return;
  }
  std::exception_ptr failure;
  std::thread other([&] {
    try {
      b();
    } catch (...) {
      failure = std::current_exception();
    }
  });
  try {
    a();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace tpdm
