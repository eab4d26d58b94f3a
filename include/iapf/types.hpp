// Basic types shared by every iapf header: fixed-size Eigen aliases, a non-owning span, agent
// state, and the small numeric guards that keep every kernel total (finite output for every input).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace iapf {

/// 3-vector of the scalar type. Fixed size: no heap, no alignment requirement (3 scalars).
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Non-owning view of a contiguous array (C++17 stand-in for std::span). Kernels take inputs as
/// spans so that the caller owns every buffer and a control step allocates nothing.
template <class T>
class Span {
 public:
  constexpr Span() noexcept = default;
  constexpr Span(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
  template <class Container, class = std::enable_if_t<std::is_convertible_v<
                                 decltype(std::declval<Container&>().data()), T*>>>
  constexpr Span(Container& c) noexcept : data_(c.data()), size_(c.size()) {}  // NOLINT(implicit)

  constexpr T* data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr T& operator[](std::size_t i) const noexcept { return data_[i]; }
  constexpr T* begin() const noexcept { return data_; }
  constexpr T* end() const noexcept { return data_ + size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Kinematic state of one UAV: the x_ui and v_ui of Eq. (1)-(2). Metres, metres per second.
template <class S>
struct AgentState {
  Vec3<S> position = Vec3<S>::Zero();  ///< x_ui [m]
  Vec3<S> velocity = Vec3<S>::Zero();  ///< v_ui [m/s]
};

namespace detail {

/// Smallest length the kernels divide by [m]. Below it a direction is undefined and the kernels
/// return a zero direction (a documented convention, see docs/model.md, "degenerate geometry").
template <class S>
constexpr S tiny_length() noexcept {
  return std::is_same_v<S, float> ? S(1e-4) : S(1e-9);
}

template <class S>
inline bool all_finite(const Vec3<S>& v) noexcept {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// 0 for a finite x, NaN for an infinite or NaN one (x - x, the test Eigen's allFinite() uses);
/// sums of these test many values for finiteness with one comparison.
template <class S>
inline S finite_probe(S x) noexcept {
  return x - x;
}

template <class S>
inline S finite_probe(const Vec3<S>& v) noexcept {
  return (v.x() - v.x()) + (v.y() - v.y()) + (v.z() - v.z());
}

/// The smallest x >= 0 with std::sqrt(x) >= t (+infinity for t = +infinity, NaN for a NaN t, 0
/// for t <= 0): then sqrt(x) >= t exactly when x >= it, since a correctly rounded square root
/// is monotonic. Lets a distance test skip the square root and keep its exact answer.
template <class S>
inline S smallest_square_with_root_at_least(S t) noexcept {
  if (std::isnan(t)) return t;
  if (!(t > S(0))) return S(0);
  const S inf = std::numeric_limits<S>::infinity();
  S x = t * t;  // within an ulp or two of the answer (or +infinity when t * t overflows)
  while (x > S(0) && std::sqrt(std::nextafter(x, S(0))) >= t) x = std::nextafter(x, S(0));
  while (x < inf && !(std::sqrt(x) >= t)) x = std::nextafter(x, inf);
  return x;
}

/// v / |v|, or zero when |v| is below tiny_length (coincident points have no direction).
template <class S>
inline Vec3<S> unit_or_zero(const Vec3<S>& v, S norm) noexcept {
  return norm > tiny_length<S>() ? Vec3<S>(v / norm) : Vec3<S>::Zero();
}

template <class S>
inline Vec3<S> unit_or_zero(const Vec3<S>& v) noexcept {
  return unit_or_zero(v, v.norm());
}

/// exp(x) with x clamped to [-cap, cap]. The paper's gains e^{1/rho} (Eq. 14), e^{v_o - rho}
/// (Eq. 18) and e^{rho} (Eq. 23) overflow; the cap is a documented model parameter.
template <class S>
inline S capped_exp(S x, S cap) noexcept {
  if (!(x == x)) return S(1);  // NaN argument: neutral gain (cannot happen from validated input)
  return std::exp(x < -cap ? -cap : (x > cap ? cap : x));
}

/// Scales v down to magnitude `limit` when it is longer; maps non-finite input to zero. Computes
/// the norm of v / max|v_k| so that finite vectors whose norm overflows keep their direction.
template <class S>
inline Vec3<S> saturate(const Vec3<S>& v, S limit) noexcept {
  if (!all_finite(v)) return Vec3<S>::Zero();
  const S m = v.cwiseAbs().maxCoeff();
  if (m == S(0)) return v;
  const Vec3<S> w = v / m;
  const S n = w.norm();  // in [1, sqrt(3)]
  if (m <= limit / n) return v;
  return w * (limit / n);
}

/// saturate(v, limit) with a fast path for the common case: a v whose squared norm is finite and at
/// most limit^2 is returned unchanged (saturate() returns it unchanged too, up to the rounding of
/// the comparison at |v| = limit). Non-finite, overflowing or too long vectors go to saturate().
template <class S>
inline Vec3<S> saturate_fast(const Vec3<S>& v, S limit) noexcept {
  const S n2 = v.squaredNorm();  // NaN for a NaN component, +inf for an infinite one
  if (n2 <= limit * limit && n2 < std::numeric_limits<S>::infinity()) return v;
  return saturate(v, limit);
}

}  // namespace detail
}  // namespace iapf
