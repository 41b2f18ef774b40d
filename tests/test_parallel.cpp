// Thread counts and run_both (src/parallel.cpp).
#include <gtest/gtest.h>

#include "pairs.hpp"
#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>
#include "surfaces.hpp"
#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/components.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/tensor_distance.hpp"

using namespace tpdm;

using namespace tpdm::test;

TEST(Parallel, RunBothRunsBothAndRethrowsTheFirstFailure) {
  for (int threads : {1, 2}) {
    set_thread_count(threads);
    int a = 0, b = 0;
    run_both([&] { a = 1; }, [&] { b = 2; });
    EXPECT_EQ(a + b, 3);
    auto fail = [](const char* what) { return [what] { throw Error(ErrorCode::bad_input, what); }; };
    auto message = [](const std::function<void()>& x, const std::function<void()>& y) {
      try {
        run_both(x, y);
      } catch (const Error& e) {
        return std::string(e.what());
      }
      return std::string("no error");
    };
    EXPECT_EQ(message(fail("first"), fail("second")), "first") << threads;
    EXPECT_EQ(message([] {}, fail("second")), "second") << threads;
    EXPECT_EQ(message(fail("first"), [] {}), "first") << threads;
  }
  set_thread_count(0);
}
