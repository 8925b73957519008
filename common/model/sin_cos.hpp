#pragma once
// sin and cos of an angle, remembered for the last angle asked on this thread.
//
// Why: the batch step asks for the same pitch twice in a row: the controller's measurement (depth rate
// h' = w cos(theta) - U sin(theta)) and then the plant's next first RK4 stage, both of the state the plant
// just reached. The angle is compared by its bits (so -0 and +0 stay apart), and a hit returns the values
// the library computed for it: the same results to the last bit, one sincos call of five saved per step.
#include <bit>
#include <cmath>
#include <cstdint>

namespace dive::model {

struct SinCos {
  double sin = 0.0, cos = 1.0;
};

inline SinCos sin_cos(double angle_rad) {
  thread_local std::uint64_t last_bits = std::bit_cast<std::uint64_t>(0.0);
  thread_local SinCos last{};  // sin(+0) = +0, cos(+0) = 1
  const auto bits = std::bit_cast<std::uint64_t>(angle_rad);
  if (bits != last_bits) {
    last = {std::sin(angle_rad), std::cos(angle_rad)};
    last_bits = bits;
  }
  return last;
}

}  // namespace dive::model
