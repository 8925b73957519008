#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "model/pair_store.hpp"
#include "model/sin_cos.hpp"

using dive::model::sin_cos;

namespace {
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// The remembered pair must be exactly what the library gives for that angle, whatever came before.
void expect_library_bits(double angle_rad) {
  const auto sc = sin_cos(angle_rad);
  EXPECT_EQ(bits(sc.sin), bits(std::sin(angle_rad))) << angle_rad;
  EXPECT_EQ(bits(sc.cos), bits(std::cos(angle_rad))) << angle_rad;
}
}  // namespace

TEST(SinCos, EqualsTheLibraryToTheBitOnRepeatsAndChanges) {
  for (double a : {0.3, 0.3, 0.3000000000000001, 0.3, -1.2, 1e-9, 1e-9, 3.0, 0.0})
    expect_library_bits(a);
}

TEST(SinCos, MinusZeroIsNotTheRememberedPlusZero) {
  // -0 == +0 as doubles, but sin(-0) is -0: the memory is keyed on the angle's bits.
  expect_library_bits(0.0);
  const auto minus = sin_cos(-0.0);
  EXPECT_TRUE(std::signbit(minus.sin));
  expect_library_bits(-0.0);
  EXPECT_FALSE(std::signbit(sin_cos(0.0).sin));
}

TEST(SinCos, NotANumberGivesNotANumberAndIsForgottenAfter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(sin_cos(nan).sin));
  EXPECT_TRUE(std::isnan(sin_cos(nan).cos));
  expect_library_bits(0.7);
}

TEST(PairStore, WritesBothLanesInOrder) {
  double out[2] = {0.0, 0.0};
  dive::store_pair(out, -1.5, 2.25);
  EXPECT_EQ(out[0], -1.5);
  EXPECT_EQ(out[1], 2.25);
}
