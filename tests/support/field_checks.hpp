// Random points and directions, and the gradient check of the potential-field tests
// (tests/fields/test_*.cpp): a force of the paper is the negative gradient of its potential (gains
// held fixed, as the paper differentiates), checked by central differences.
//
// Tolerance: with step h = eps^(1/3) L (L = distance from the point to the nearest branch boundary
// or singularity), truncation and rounding errors of the central difference are both of order
// eps^(2/3) |U| / L. The kernels' potentials are power laws in d of order at most 4 (1/d^2 times
// 1/d^2 terms) whose third derivative is at most ~5*6*7/6 = 35 |U| / L^3 relative; with a margin
// for the float evaluation of U itself we allow 200 eps^(2/3) (|U| / L + |F|).
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/num_diff.hpp"
#include "iapf/types.hpp"

namespace iapf_test {

using iapf::Vec3;

template <class S>
S gradient_tolerance(S potential, S force_norm, S scale) {
  const S eps23 = std::pow(std::numeric_limits<S>::epsilon(), S(2) / S(3));
  return S(200) * eps23 * (std::abs(potential) / scale + force_norm);
}

template <class S>
Vec3<S> random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3<S> v;
  do {
    v = Vec3<S>(S(n(rng)), S(n(rng)), S(n(rng)));
  } while (v.norm() < S(1e-3));
  return v.normalized();
}

template <class S>
S uniform(std::mt19937& rng, double lo, double hi) {
  return S(std::uniform_real_distribution<double>(lo, hi)(rng));
}

// Checks F == -grad U at x with tolerance from the scalar type; returns false with a message.
template <class S, class U>
void check_gradient(U&& potential, const Vec3<S>& x, const Vec3<S>& force, S scale) {
  const S h = iapf::central_difference_step(scale);
  const Vec3<S> num = -iapf::numerical_gradient<S>(potential, x, h);
  const S tol = gradient_tolerance(potential(x), force.norm(), scale);
  INFO("x = " << x.transpose() << "  force = " << force.transpose()
              << "  -grad U = " << num.transpose() << "  tol = " << tol);
  CHECK((force - num).norm() <= tol);
}

}  // namespace iapf_test
