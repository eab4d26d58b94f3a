// Central-difference gradient of a scalar function of a 3-vector, for checking that every force
// kernel is the negative gradient of its potential (tests, and users adding their own fields).
#pragma once

#include <cmath>
#include <limits>

#include "iapf/types.hpp"

namespace iapf {

/// Step that balances truncation (h^2) against rounding (eps/h) error: h = eps^(1/3) * scale,
/// giving a relative error of order eps^(2/3) for a function varying on length `scale`.
template <class S>
inline S central_difference_step(S scale) noexcept {
  return std::cbrt(std::numeric_limits<S>::epsilon()) * scale;
}

/// grad f(x) by central differences with step h along each axis.
template <class S, class F>
inline Vec3<S> numerical_gradient(F&& f, const Vec3<S>& x, S h) {
  Vec3<S> g;
  for (int k = 0; k < 3; ++k) {
    Vec3<S> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    g[k] = (f(xp) - f(xm)) / (xp[k] - xm[k]);  // the representable step, not 2h
  }
  return g;
}

}  // namespace iapf
