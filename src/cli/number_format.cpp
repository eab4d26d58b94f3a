#include "number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace iapf::cli {

namespace {

// 10^0 .. 10^22: every one an exact double.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// "00" "01" ... "99".
constexpr char kTwoDigits[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

char* exact_g9(char* first, double v) noexcept {
  return std::to_chars(first, first + kG9Chars, v, std::chars_format::general, 9).ptr;
}

/// floor(e log10(2)) for |e| < 1650 (78913 / 2^18 is log10(2) to 6e-8), without relying on the
/// right shift of a negative number.
int floor_log10_pow2(int e) noexcept {
  const int t = e * 78913;
  return t >= 0 ? t >> 18 : -((-t + (1 << 18) - 1) >> 18);
}

}  // namespace

char* format_g9(char* first, double v) noexcept {
  const double a = std::fabs(v);
  // The fast path: decimal exponents X in [-13, 29], so that both scales tried below,
  // 10^(8 - X0) and 10^(7 - X0) with X0 in {X - 1, X}, are exact doubles (|k| <= 22).
  if (!(a >= 1e-13 && a < 1e30)) return exact_g9(first, v);
  // X0 = floor(log10 2^e) <= X = floor(log10 a) <= X0 + 1, e = a's binary exponent (a is
  // normal here; read from the bits: std::ilogb is a library call).
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  int x = floor_log10_pow2(static_cast<int>((bits >> 52) & 0x7ff) - 1023);
  // p = a 10^(8 - x), rounded once: within half an ulp of the exact product. Since
  // 10^x <= a, p >= 1e8; if p >= 1e9, x was one short.
  const auto scaled = [a](int k) { return k >= 0 ? a * kPow10[k] : a / kPow10[-k]; };
  double p = scaled(8 - x);
  if (p >= 1e9) p = scaled(8 - ++x);
  // The nine digits are the integer nearest to the exact product. Every n + 1/2 below 2^30 is a
  // double and rounding is monotonic, so the exact product is above (below) n + 1/2 whenever p
  // is: only p = n + 1/2 itself leaves the side open, and then the exact path decides.
  auto digits = static_cast<std::uint32_t>(p);  // floor: p > 0 (std::floor is a call on x86-64)
  const double fraction = p - static_cast<double>(digits);  // exact (Sterbenz)
  if (fraction == 0.5) return exact_g9(first, v);
  if (fraction > 0.5) ++digits;  // now in [1e8, 1e9] (argued above)
  if (digits < 100000000u) return exact_g9(first, v);  // cannot happen; never print wrong
  if (digits == 1000000000u) {  // rounded up to the next power of ten
    digits = 100000000u;
    ++x;
  }
  // The nine digits, two at a time from independent quotients: a loop of nine divisions by 10
  // was a chain of dependent multiplications, most of the function's time.
  char d[9];
  const std::uint32_t rest = digits % 100000000u, high = rest / 10000u, low = rest % 10000u;
  d[0] = static_cast<char>('0' + digits / 100000000u);
  std::memcpy(d + 1, kTwoDigits + 2 * (high / 100u), 2);
  std::memcpy(d + 3, kTwoDigits + 2 * (high % 100u), 2);
  std::memcpy(d + 5, kTwoDigits + 2 * (low / 100u), 2);
  std::memcpy(d + 7, kTwoDigits + 2 * (low % 100u), 2);
  int n = 9;  // significant digits without the trailing zeros (%g drops them)
  while (n > 1 && d[n - 1] == '0') --n;

  char* out = first;
  *out = '-';  // kept only for a negative v: no branch to mispredict on a random sign
  out += std::signbit(v) ? 1 : 0;
  if (x < -4 || x >= 9) {  // %g's choice of style for precision 9: d.ddde+XX
    *out++ = d[0];
    if (n > 1) {
      *out++ = '.';
      std::memcpy(out, d + 1, static_cast<std::size_t>(n - 1));
      out += n - 1;
    }
    *out++ = 'e';
    *out++ = x < 0 ? '-' : '+';
    const int e = x < 0 ? -x : x;  // at least two digits, as printf writes them
    *out++ = static_cast<char>('0' + e / 10);
    *out++ = static_cast<char>('0' + e % 10);
    return out;
  }
  if (x >= 0) {  // ddd.ddd, with zeros up to the decimal point when the digits end before it
    const int whole_digits = x + 1;
    for (int i = 0; i < whole_digits; ++i) *out++ = i < n ? d[i] : '0';
    if (n > whole_digits) {
      *out++ = '.';
      std::memcpy(out, d + whole_digits, static_cast<std::size_t>(n - whole_digits));
      out += n - whole_digits;
    }
    return out;
  }
  *out++ = '0';  // 0.000ddd for x in [-4, -1]
  *out++ = '.';
  for (int i = 0; i < -x - 1; ++i) *out++ = '0';
  std::memcpy(out, d, static_cast<std::size_t>(n));
  return out + n;
}

}  // namespace iapf::cli
