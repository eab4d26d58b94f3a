// UAV 1 of the paper's diamond (§5.1) and the paper's controller parameters, shared by the
// controller tests of the core (tests/test_controller.cpp) and of the FCL backend.
#pragma once

#include "iapf/controller.hpp"

namespace iapf_test {

using iapf::Algorithm;
using iapf::ControllerParams;
using iapf::UavSetup;
using iapf::Vec3;

template <class S>
inline ControllerParams<S> paper_params(Algorithm a = Algorithm::iapf_consensus) {
  ControllerParams<S> p;  // §5.1: q = 0.5, gamma = (0.001, 0.5, 1)
  p.algorithm = a;
  p.repulsive.d_min = S(2);
  p.repulsive.d_max = S(20);
  p.inter_uav.d_min = S(5);
  p.inter_uav.d_max = S(100);
  return p;
}

template <class S>
inline UavSetup<S> uav1() {  // UAV 1 of the diamond: links to 2 and 3 with a_ij = 2, d_uij = 40 m
  UavSetup<S> u;
  u.id = 1;
  u.target = Vec3<S>(S(470), S(30), S(129.6));
  u.formation_offset = Vec3<S>(S(0), S(0), S(34.641016));
  u.links = {{2, S(2), S(40)}, {3, S(2), S(40)}};
  return u;
}

}  // namespace iapf_test
