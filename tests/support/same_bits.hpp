// Bitwise equality, for the tests that require a culled, threaded or differently set-up
// computation to give exactly the bits of its reference (tests/sim/test_simulator.cpp,
// test_proximity.cpp, test_spatial_grid.cpp).
#pragma once

#include <cstring>

#include "iapf/types.hpp"

namespace iapf_test {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

inline bool same_bits(const iapf::Vec3<double>& a, const iapf::Vec3<double>& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

}  // namespace iapf_test
