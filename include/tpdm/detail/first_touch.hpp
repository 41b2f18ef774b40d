// Arrays whose memory the parallel loop that fills them touches first.
//
// std::vector<T>(n) zeroes its n elements on the calling thread before any
// loop can fill them, so the page faults of fresh memory (on a virtual
// machine, about 1-2 ms per MB the first time the host backs a page) run on
// one thread. A vector with this allocator leaves trivially constructible
// elements uninitialized on resize; the filling loop, run in parallel, then
// faults its own pages. Only for arrays whose every element is written
// before it is read.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace tpdm {

template <class T>
struct FirstTouchAllocator : std::allocator<T> {
  using value_type = T;
  FirstTouchAllocator() noexcept = default;
  template <class U>
  FirstTouchAllocator(const FirstTouchAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = FirstTouchAllocator<U>;
  };
  // Default-initialization (nothing, for trivial types) instead of value-initialization (zeros).
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T, class U>
bool operator==(const FirstTouchAllocator<T>&, const FirstTouchAllocator<U>&) noexcept {
  return true;
}

// A vector filled by a parallel loop after resize().
template <class T>
using FirstTouchVector = std::vector<T, FirstTouchAllocator<T>>;

}  // namespace tpdm
