#pragma once
// Bisection for the threshold of a predicate that passes on one side of it and fails on the other
// (dive-sim robustness's two searches: the largest delay held, the smallest plane rate that keeps Ts).
// Pure and header-only: the predicate is the only thing it calls.
#include <cmath>

namespace dive::sim {

template <class T>
struct Bracket {
  T pass;  // pred(pass) held
  T fail;  // pred(fail) did not
};

// Given pred(pass) true and pred(fail) false (pass may lie below or above fail), evaluates pred at the
// midpoint and moves the end of the same verdict there until |fail - pass| <= tol; returns the
// narrowed bracket. pass is then the largest passing value found (the smallest, when pass > fail)
// within tol of the threshold, for a predicate monotone over the bracket (for one that is not, some
// pass/fail boundary inside it). Integral T bisects on whole numbers: tol = 1 gives neighbours.
// The ends themselves are never evaluated (the caller knows them). pred is called once per halving.
template <class T, class Pred>
Bracket<T> bisect_threshold(T pass, T fail, T tol, Pred&& pred) {
  while (std::abs(fail - pass) > tol) {
    const T mid = pass + (fail - pass) / 2;
    if (mid == pass || mid == fail) break;  // no representable point between (tol below resolution)
    if (pred(mid)) pass = mid;
    else fail = mid;
  }
  return {pass, fail};
}

}  // namespace dive::sim
