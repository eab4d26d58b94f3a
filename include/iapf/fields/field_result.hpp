// What every field kernel returns: the force and whether the UAV is in a region where the paper's
// potential is +infinity (Eq. 16-17 inside d_omin; optionally inside d_umin for UAV pairs).
#pragma once

#include <cstddef>
#include <limits>

#include "iapf/lanes.hpp"
#include "iapf/types.hpp"

namespace iapf {

/// Result of one field kernel. Forces are in the field's length unit (see FieldScales): the kernels
/// are the paper's formulas applied to positions already divided by the length unit.
template <class S>
struct FieldForce {
  Vec3<S> force = Vec3<S>::Zero();
  /// True when the paper's potential is +infinity here (Eq. 16-17: ||x - x_op|| <= d_omin). `force`
  /// is then a unit vector pointing out of the forbidden region; the controller lets every such
  /// term dominate the finite ones, as +infinity dominates any finite force.
  bool barrier = false;
};

/// A sum of field terms (Eq. 27 sums F_uopi over the obstacles and F_uij over the UAVs) with the
/// +infinity (barrier) terms kept apart: a barrier's unit push goes to `barrier`, a finite force to
/// `finite`.
template <class S>
struct ForceSum {
  Vec3<S> finite = Vec3<S>::Zero();
  Vec3<S> barrier = Vec3<S>::Zero();
  bool any_barrier = false;

  void add(const FieldForce<S>& f) noexcept {
    if (f.barrier) {
      any_barrier = true;
      barrier += f.force;
    } else {
      finite += f.force;
    }
  }
};

/// Scales shared by all fields (Eq. 6-24) and applied identically to every algorithm. The defaults
/// are the literal reading of the paper: lengths in metres, speeds in m/s.
template <class S>
struct FieldScales {
  /// [m] Every length entering Eq. 6-24 (distances, d_omin, d_omax, d_umin, d_umax, d_uij and the
  /// rho's of Eq. 15, 19, 24) is measured in this unit. Literal reading: 1 m.
  S length_unit = S(1);
  /// [m/s] The obstacle speed v_o in the exponent of Eq. 18 is measured in this unit. Literal: 1
  /// m/s.
  S velocity_unit = S(1);
  /// Cap on |exponent| in the gains e^{+-1/rho} (Eq. 14), e^{v_o - rho} (Eq. 18), e^{+-rho} (Eq.
  /// 23). The literal gains overflow (1/rho -> inf at ||x - x_t|| = d_uij); e^30 ~ 1e13 is finite
  /// in float and double even when multiplied by a 1e6 m distance.
  S exponent_cap = S(30);
  /// Magnitude cap of every finite field force [field units]: keeps the output bounded near the
  /// 1/d^3 singularities. Never reached with validated d_omin, d_umin in the literal reading.
  S force_limit = S(1e6);
};

namespace detail {

/// Caps |f| at `limit` (a field's output must stay bounded and finite). Forces well inside the
/// cap (the usual case) take saturate_fast()'s one-comparison path.
template <class S>
inline FieldForce<S> bounded(const Vec3<S>& f, S limit) noexcept {
  FieldForce<S> out;
  out.force = saturate_fast(f, limit);
  return out;
}

/// The "+infinity" region: a unit push along `outward`.
template <class S>
inline FieldForce<S> barrier(const Vec3<S>& outward) noexcept {
  FieldForce<S> out;
  out.force = unit_or_zero(outward);
  if (out.force.isZero()) out.force = Vec3<S>::UnitZ();  // coincident: push up, a fixed convention
  out.barrier = true;
  return out;
}

/// ForceSum for the lane kernels (repulsive_forces_lanes, inter_uav_forces_lanes): each lane's
/// finite forces summed in its own lane, and the rare lanes (a barrier; a force that bounded()
/// would cap or that is not finite) added to a ForceSum one by one, as the scalar loops add them.
template <class S>
struct LaneForceSum {
  using L = Lanes<S>;
  using Mask = typename L::Mask;
  S force_limit;
  L total[3];
  L limit2, inf;

  explicit LaneForceSum(S limit) noexcept
      : force_limit(limit),
        total{L::broadcast(S(0)), L::broadcast(S(0)), L::broadcast(S(0))},
        limit2(L::broadcast(limit * limit)),
        inf(L::broadcast(std::numeric_limits<S>::infinity())) {}

  /// One group's forces f: the lanes in range whose |f| is within the cap go to the lane sums
  /// (bounded()'s fast path), the others in range through bounded() into `sum`, the barrier lanes
  /// as barrier(outward(i)). Only the first `count` lanes are bodies (the rest are padding).
  template <class Outward>
  void add(const L (&f)[3], Mask in_range, Mask barrier_lanes, std::size_t count,
           ForceSum<S>& sum, Outward&& outward) noexcept {
    const L zero = L::broadcast(S(0));
    const L n2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const Mask fast = in_range & (n2 <= limit2) & (n2 < inf);
    for (int c = 0; c < 3; ++c) total[c] = total[c] + select(fast, f[c], zero);
    if (!(barrier_lanes | (in_range & ~fast)).any()) return;
    S fs[3][L::size];
    for (int c = 0; c < 3; ++c) f[c].store(fs[c]);
    for (std::size_t i = 0; i < L::size && i < count; ++i) {
      if (barrier_lanes.lane(i)) {
        sum.add(barrier(outward(i)));
      } else if (in_range.lane(i) && !fast.lane(i)) {
        sum.add(bounded(Vec3<S>(fs[0][i], fs[1][i], fs[2][i]), force_limit));
      }
    }
  }

  /// Adds the lane sums to sum.finite.
  void finish(ForceSum<S>& sum) const noexcept {
    sum.finite += Vec3<S>(total[0].sum(), total[1].sum(), total[2].sum());
  }
};

}  // namespace detail
}  // namespace iapf
