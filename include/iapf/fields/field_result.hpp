// What every field kernel returns: the force and whether the UAV is in a region where the paper's
// potential is +infinity (Eq. 16-17 inside d_omin; optionally inside d_umin for UAV pairs).
#pragma once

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

}  // namespace detail
}  // namespace iapf
