// Lane-parallel arithmetic for the batched field kernels (Eq. 17-20 over obstacles, Eq. 21-24 over
// UAV pairs): a thin value wrapper over Eigen's packet primitives, so that a kernel reads like its
// scalar form while it evaluates several bodies per instruction: 2 doubles or 4 floats with SSE2
// (x86-64's baseline) and NEON (aarch64), 4 doubles with AVX; at most 4 lanes (Lanes::Packet).
// Eigen is the only dependency. Where Eigen has no packets for S (a Cortex-M7,
// EIGEN_DONT_VECTORIZE, long double), lanes_available<S> is false and the kernels keep their
// scalar loops.
//
// Eigen's packet functions (Eigen/src/Core/GenericPacketMath.h) live in Eigen::internal; they are
// the layer Eigen's own vectorised expressions are built on and have kept their names since 3.3.
// Only this header touches them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace iapf::detail {

/// Whether S has SIMD packets with the operations the lane kernels need (division, square root)
/// and more than one lane.
template <class S>
inline constexpr bool lanes_available =
    Eigen::internal::packet_traits<S>::Vectorizable &&
    Eigen::internal::packet_traits<S>::HasDiv && Eigen::internal::packet_traits<S>::HasSqrt &&
    Eigen::internal::unpacket_traits<typename Eigen::internal::find_best_packet<S, 4>::type>::size >
        1;

template <class S>
struct Lanes;

/// The lanes a batch kernel evaluates at once: a SIMD register of S, or 1 without lanes.
template <class S>
inline constexpr std::size_t lane_width = lanes_available<S> ? Lanes<S>::size : 1;

/// One SIMD register of S. Arithmetic is lane by lane and IEEE (no reassociation), so a lane
/// computes what the same scalar expression computes, up to any fused multiply-add the compiler
/// contracts.
template <class S>
struct Lanes {
  /// The widest of Eigen's packets of S with at most 4 lanes (find_best_packet: AVX-512's 8
  /// doubles or 16 floats halve to 4). Wider registers measured no faster for a step's few
  /// bodies, and GCC 12 rejects the AVX-512 intrinsics under -Wall -Werror (a -Wuninitialized
  /// false positive, fixed in GCC 13), which a user's -march=native build would hit here.
  using Packet = typename Eigen::internal::find_best_packet<S, 4>::type;
  static constexpr std::size_t size =
      static_cast<std::size_t>(Eigen::internal::unpacket_traits<Packet>::size);
  Packet v;

  /// Lanes where a comparison holds: all bits set there, zero elsewhere.
  struct Mask {
    Packet m;
    friend Mask operator&(Mask a, Mask b) noexcept { return {Eigen::internal::pand(a.m, b.m)}; }
    friend Mask operator|(Mask a, Mask b) noexcept { return {Eigen::internal::por(a.m, b.m)}; }
    /// Lanes where it does not hold (for !(a <= b): also the NaN lanes).
    Mask operator~() const noexcept {
      return {Eigen::internal::pandnot(Eigen::internal::ptrue(m), m)};
    }
    static Mask all(bool value) noexcept {
      const Packet zero = Eigen::internal::pzero(Packet());
      return {value ? Eigen::internal::ptrue(zero) : zero};
    }
    /// Whether any lane holds: one horizontal sum (0 or 1 per lane).
    bool any() const noexcept {
      const Packet one = Eigen::internal::pset1<Packet>(S(1));
      return Eigen::internal::predux(Eigen::internal::pand(m, one)) > S(0);
    }
    /// Whether lane i holds (for the rare lanes finished in scalar code).
    bool lane(std::size_t i) const noexcept {
      S bits[size];
      const Packet one = Eigen::internal::pset1<Packet>(S(1));
      Eigen::internal::pstoreu(bits, Eigen::internal::pand(m, one));
      return bits[i] != S(0);
    }
  };

  static Lanes broadcast(S s) noexcept { return {Eigen::internal::pset1<Packet>(s)}; }
  /// The `size` consecutive values at p, read one by one and packed (pgather): a packet load of
  /// values just stored one by one (a batch being filled) stalls on store forwarding; with
  /// ploadu the control step measured 4-6 % slower (paired, session 8).
  static Lanes load(const S* p) noexcept { return {Eigen::internal::pgather<S, Packet>(p, 1)}; }
  void store(S* p) const noexcept { Eigen::internal::pstoreu(p, v); }
  /// The sum of the lanes.
  S sum() const noexcept { return Eigen::internal::predux(v); }

  friend Lanes operator+(Lanes a, Lanes b) noexcept { return {Eigen::internal::padd(a.v, b.v)}; }
  friend Lanes operator-(Lanes a, Lanes b) noexcept { return {Eigen::internal::psub(a.v, b.v)}; }
  friend Lanes operator*(Lanes a, Lanes b) noexcept { return {Eigen::internal::pmul(a.v, b.v)}; }
  friend Lanes operator/(Lanes a, Lanes b) noexcept { return {Eigen::internal::pdiv(a.v, b.v)}; }
  Lanes operator-() const noexcept { return {Eigen::internal::pnegate(v)}; }
  friend Mask operator<(Lanes a, Lanes b) noexcept { return {Eigen::internal::pcmp_lt(a.v, b.v)}; }
  friend Mask operator<=(Lanes a, Lanes b) noexcept {
    return {Eigen::internal::pcmp_le(a.v, b.v)};
  }
  friend Mask operator>(Lanes a, Lanes b) noexcept { return b < a; }
  friend Mask operator>=(Lanes a, Lanes b) noexcept { return b <= a; }
  friend Mask operator==(Lanes a, Lanes b) noexcept {
    return {Eigen::internal::pcmp_eq(a.v, b.v)};
  }
};

/// f applied to each lane in scalar code (a store, the calls, a load).
template <class S, class F>
inline Lanes<S> each_lane(Lanes<S> a, F&& f) noexcept {
  S v[Lanes<S>::size];
  a.store(v);
  for (S& x : v) x = f(x);
  return Lanes<S>::load(v);
}

/// Correctly rounded square root of each lane. For float, Eigen's packet sqrt on x86 is an
/// approximation (reciprocal estimate and a Newton step) under EIGEN_FAST_MATH, its default:
/// there each lane takes std::sqrt.
template <class S>
inline Lanes<S> sqrt(Lanes<S> a) noexcept {
  if constexpr (std::is_same_v<S, float>) {
    return each_lane(a, [](S x) { return std::sqrt(x); });
  } else {
    return {Eigen::internal::psqrt(a.v)};
  }
}
template <class S>
inline Lanes<S> abs(Lanes<S> a) noexcept {
  return {Eigen::internal::pabs(a.v)};
}
/// Lane-wise min / max; for a NaN lane the result is unspecified (callers mask such lanes).
template <class S>
inline Lanes<S> min(Lanes<S> a, Lanes<S> b) noexcept {
  return {Eigen::internal::pmin(a.v, b.v)};
}
template <class S>
inline Lanes<S> max(Lanes<S> a, Lanes<S> b) noexcept {
  return {Eigen::internal::pmax(a.v, b.v)};
}
/// exp of each lane: std::exp lane by lane, so a lane's gain is bit for bit the scalar kernel's.
/// (Eigen's packet exp measured slower in the control step: its division and exponent
/// reconstruction lengthen the chain that the batches' few lanes cannot hide.)
template <class S>
inline Lanes<S> exp(Lanes<S> a) noexcept {
  return each_lane(a, [](S x) { return std::exp(x); });
}
/// mask ? a : b, lane by lane.
template <class S>
inline Lanes<S> select(typename Lanes<S>::Mask mask, Lanes<S> a, Lanes<S> b) noexcept {
  return {Eigen::internal::pselect(mask.m, a.v, b.v)};
}

/// capped_exp() (types.hpp) on lanes: exp of the argument clamped to [-cap, cap], 1 for a NaN
/// argument.
template <class S>
inline Lanes<S> capped_exp(Lanes<S> x, S cap) noexcept {
  using L = Lanes<S>;
  const L c = L::broadcast(cap);
  return select(x == x, exp(max(min(x, c), -c)), L::broadcast(S(1)));
}

}  // namespace iapf::detail
