#pragma once
// Two adjacent doubles written with one 16-byte store.
//
// Why: the hot loops read their state back as pairs (GCC vectorises them two lanes at a time), and a pair
// loaded from two 8-byte stores cannot be forwarded from the store buffer: the load waits until both
// stores retire. In the closed-loop batch step that stall sat on the serial chain several times per step
// (the L1 law's projected slopes, the plant's returned state). The arithmetic is unchanged: same values,
// same bits, written differently.
#include <cstring>

namespace dive {

[[gnu::always_inline]] inline void store_pair(void* to, double lane0, double lane1) {
  using Pair = double __attribute__((vector_size(16)));
  const Pair pair = {lane0, lane1};
  std::memcpy(to, &pair, sizeof pair);
}

}  // namespace dive
