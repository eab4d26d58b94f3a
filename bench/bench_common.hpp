// Shared set-up for the benchmarks: the diamond scenario's controller parameters
// (scenarios/diamond.yaml) and a seeded random generator. Nothing here is timed.
#pragma once

#include <cstdint>
#include <iapf/controller.hpp>
#include <random>

namespace iapf_bench {

/// scenarios/diamond.yaml's controller section, algorithm A4.
template <class S>
iapf::ControllerParams<S> diamond_params() {
  iapf::ControllerParams<S> p;
  p.algorithm = iapf::Algorithm::iapf_consensus;
  p.attractive.switch_distance = S(40);
  p.repulsive.d_min = S(2);
  p.repulsive.d_max = S(20);
  p.repulsive.q = S(0.5);
  p.inter_uav.d_min = S(5);
  p.inter_uav.d_max = S(100);
  p.inter_uav.attraction = iapf::InterUavAttraction::deviation;
  p.inter_uav.inner_region = iapf::InnerRegion::barrier;
  p.scales.length_unit = S(10);
  p.velocity_damping = S(1);
  p.unlinked_weight = S(1);
  p.unlinked_distance = S(10);
  return p;
}

/// Fixed seed: every run benchmarks the same geometry.
inline std::mt19937_64 rng(std::uint64_t stream) { return std::mt19937_64(0x1a9f5eedULL + stream); }

}  // namespace iapf_bench
