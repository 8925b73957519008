// sim::bisect_threshold (sim/bisect.hpp), the search shared by dive-sim robustness's delay margin and
// plane-rate limit: on predicates whose threshold is known exactly, it must bracket that threshold
// within tol, in the number of halvings log2(range / tol) says, never evaluating the ends.
#include "sim/bisect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using dive::sim::bisect_threshold;

TEST(BisectThreshold, LargestPassingRealWithinTol) {
  const double threshold = 3.7, lo = 0.0, hi = 10.0, tol = 1e-3;
  std::vector<double> asked;
  const auto b = bisect_threshold(lo, hi, tol, [&](double x) {
    asked.push_back(x);
    return x <= threshold;
  });
  EXPECT_LE(b.pass, threshold);
  EXPECT_GT(b.fail, threshold);
  EXPECT_LE(b.fail - b.pass, tol);
  // Each evaluation halves the bracket: ceil(log2(10 / 1e-3)) = 14 halvings reach tol.
  EXPECT_EQ(asked.size(), static_cast<std::size_t>(std::ceil(std::log2((hi - lo) / tol))));
  for (const double x : asked) {
    EXPECT_GT(x, lo);
    EXPECT_LT(x, hi);
  }
}

TEST(BisectThreshold, WholeStepsEndOnNeighbours) {
  // The delay search: held up to 8715 steps, lost from 8716, bracket from the doubling [8192, 16384].
  const auto b = bisect_threshold(8192L, 16384L, 1L, [](long n) { return n <= 8715; });
  EXPECT_EQ(b.pass, 8715);
  EXPECT_EQ(b.fail, 8716);
}

TEST(BisectThreshold, SmallestPassingWhenPassIsTheUpperEnd) {
  // The rate search: fast enough passes, so pass starts above fail; in log rate, to 1 % in ratio.
  const double threshold = 1.1, tol = std::log1p(0.01);
  const auto b = bisect_threshold(std::log(100.0), std::log(0.01), tol,
                                  [&](double x) { return std::exp(x) >= threshold; });
  EXPECT_GE(std::exp(b.pass), threshold);
  EXPECT_LT(std::exp(b.fail), threshold);
  EXPECT_LE(std::exp(b.pass) / std::exp(b.fail), 1.01 + 1e-12);
}

TEST(BisectThreshold, BracketAlreadyWithinTolIsNotEvaluated) {
  int calls = 0;
  const auto b = bisect_threshold(4L, 5L, 1L, [&](long) { return ++calls > 0; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(b.pass, 4);
  EXPECT_EQ(b.fail, 5);
}

TEST(BisectThreshold, StopsWhenNoPointLiesBetween) {
  // tol = 0 on doubles: it must stop at adjacent doubles around the threshold, not loop forever.
  const double threshold = 0.3;
  const auto b = bisect_threshold(0.0, 1.0, 0.0, [&](double x) { return x <= threshold; });
  EXPECT_LE(b.pass, threshold);
  EXPECT_GT(b.fail, threshold);
  EXPECT_EQ(std::nextafter(b.pass, 1.0), b.fail);
}

}  // namespace
